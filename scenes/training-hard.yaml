# The training set of run 3 of the far-range detector (models/README.md):
# training-far.yaml's entries, with three times the descents that hold no
# marker but its look-alikes, and far descents in fog.
#
#   ldy generate --scene scenes/training-hard.yaml --out sets/training-hard --seed 21
recipe:
  - {scene: morning-far.yaml,           sequences: 6,  images: 180}
  - {scene: morning-close.yaml,         sequences: 6,  images: 90}
  - {scene: afternoon-far.yaml,         sequences: 6,  images: 180}
  - {scene: afternoon-close.yaml,       sequences: 6,  images: 90}
  - {scene: evening-far.yaml,           sequences: 10, images: 300}
  - {scene: evening-close.yaml,         sequences: 6,  images: 90}
  - {scene: training-far-concrete.yaml, sequences: 12, images: 300}
  - {scene: training-far-grounds.yaml,  sequences: 12, images: 300}
  - {scene: training-far-fog.yaml,      sequences: 12, images: 300}
  - {scene: training-no-marker.yaml,    sequences: 24, images: 480}
