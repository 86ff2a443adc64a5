# The training set of the far-range detector (models/README.md): the six
# paper conditions of Table 5 (half of training-mix.yaml), far descents over
# bright concrete under key exposure and over every ground, and descents with
# no marker but its look-alikes.
#
#   ldy generate --scene scenes/training-far.yaml --out sets/training-far --seed 9
recipe:
  - {scene: morning-far.yaml,           sequences: 8,  images: 240}
  - {scene: morning-close.yaml,         sequences: 8,  images: 120}
  - {scene: afternoon-far.yaml,         sequences: 8,  images: 240}
  - {scene: afternoon-close.yaml,       sequences: 8,  images: 120}
  - {scene: evening-far.yaml,           sequences: 8,  images: 240}
  - {scene: evening-close.yaml,         sequences: 8,  images: 120}
  - {scene: training-far-concrete.yaml, sequences: 16, images: 400}
  - {scene: training-far-grounds.yaml,  sequences: 16, images: 400}
  - {scene: training-no-marker.yaml,    sequences: 8,  images: 160}
