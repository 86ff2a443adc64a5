<?xml version="1.0"?>
<annotation>
  <folder>training-no-marker</folder>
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
</annotation>
