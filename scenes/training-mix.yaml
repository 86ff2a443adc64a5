# The training set of the shipped detector (models/README.md): the six paper
# conditions of Table 5, many short descents rather than few long ones, so that
# ground, marker yaw, wind and distractors vary as much as possible for the
# number of images a 2-core machine can render and train on.
#
#   ldy generate --scene scenes/training-mix.yaml --out sets/training-mix --seed 5
recipe:
  - {scene: morning-far.yaml,     sequences: 16, images: 480}
  - {scene: morning-close.yaml,   sequences: 16, images: 240}
  - {scene: afternoon-far.yaml,   sequences: 16, images: 480}
  - {scene: afternoon-close.yaml, sequences: 16, images: 240}
  - {scene: evening-far.yaml,     sequences: 16, images: 480}
  - {scene: evening-close.yaml,   sequences: 16, images: 240}
