<?xml version="1.0"?>
<annotation>
  <folder>benchmark-set</folder>
  <filename>seq0000_00000.jpg</filename>
  <source>
    <database>ldy synthetic landing marker</database>
    <annotation>ldy ground truth</annotation>
    <image>ldy render</image>
  </source>
  <size>
    <width>1280</width>
    <height>720</height>
    <depth>3</depth>
  </size>
  <segmented>0</segmented>
  <object>
    <name>marker</name>
    <pose>Unspecified</pose>
    <truncated>0</truncated>
    <difficult>0</difficult>
    <bndbox>
      <xmin>634</xmin>
      <ymin>358</ymin>
      <xmax>652</xmax>
      <ymax>376</ymax>
    </bndbox>
  </object>
</annotation>
