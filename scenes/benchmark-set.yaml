# The fixed benchmark set of docs/report/: one whole descent of each of the
# paper's six conditions (Table 5), every frame (so trackers see 30 fps),
# 774 frames in all.
#
#   ldy generate --scene scenes/benchmark-set.yaml --out sets/benchmark --seed 2018
recipe:
  - {scene: morning-far.yaml,     sequences: 1, images: 219}
  - {scene: morning-close.yaml,   sequences: 1, images: 68}
  - {scene: afternoon-far.yaml,   sequences: 1, images: 172}
  - {scene: afternoon-close.yaml, sequences: 1, images: 46}
  - {scene: evening-far.yaml,     sequences: 1, images: 201}
  - {scene: evening-close.yaml,   sequences: 1, images: 68}
