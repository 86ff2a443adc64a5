name: far
seed: 3
trajectory:
  start_altitude_m: {uniform: [40, 60]}
  yaw_deg: {normal: [0, 10]}
ground:
  texture: {choice: [grass, asphalt]}
distractors:
  discs: {choice: [0, 2]}
