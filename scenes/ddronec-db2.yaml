# A dataset the size of the paper's DDroneC-DB2 (Table 5 of Nguyen et al.
# 2018): 10,642 images across the six conditions, in the table's numbers.
# Close sets merge the table's two close rows (DDroneC-DB2 and DB1 images).
#
#   ldy generate --scene scenes/ddronec-db2.yaml --out ddronec-db2
#
# Each sequence is one descent with its own seed; a sequence's images are
# spread evenly over its descent.
recipe:
  - {scene: morning-far.yaml,     sequences: 16, images: 3088}   # 5.5 m/s: up to 219 frames each
  - {scene: morning-close.yaml,   sequences: 26, images: 1066}   # 641 + 425; 4 m/s: up to 68 frames
  - {scene: afternoon-far.yaml,   sequences: 14, images: 2140}   # 7 m/s: up to 172 frames
  - {scene: afternoon-close.yaml, sequences: 20, images: 500}    # 352 + 148; 6 m/s: up to 46 frames
  - {scene: evening-far.yaml,     sequences: 17, images: 3238}   # 6 m/s: up to 201 frames
  - {scene: evening-close.yaml,   sequences: 14, images: 610}    # 326 + 284; 4 m/s: up to 68 frames
