#!/usr/bin/env python3
"""Reads a Pascal VOC file the way common loaders do (torchvision's
VOCDetection parses with xml.etree.ElementTree) and prints one line per object:
name truncated difficult xmin ymin xmax ymax, after a first line: filename width height depth."""
import sys
import xml.etree.ElementTree as ET

root = ET.parse(sys.argv[1]).getroot()
size = root.find("size")
print(root.findtext("filename"), size.findtext("width"), size.findtext("height"), size.findtext("depth"))
for obj in root.iter("object"):
    box = obj.find("bndbox")
    print(obj.findtext("name"), int(obj.findtext("truncated")), int(obj.findtext("difficult")),
          *(int(box.findtext(k)) for k in ("xmin", "ymin", "xmax", "ymax")))
