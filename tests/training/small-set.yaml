# A small, easy set for the training test: close descents (8 m to 2 m) at
# half resolution, no camera effects.
name: small-training-set
seed: 3
camera:
  width: 640
  height: 360
trajectory:
  start_altitude_m: 8
  end_altitude_m: 2
  descent_speed_mps: 6
  offset_start_m: [{uniform: [-1.5, 1.5]}, {uniform: [-1, 1]}]
  offset_end_m: [{uniform: [-0.5, 0.5]}, {uniform: [-0.3, 0.3]}]
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: {choice: [grass, asphalt, concrete]}
lighting:
  time_of_day: afternoon
