# Far-range training descents over bright concrete under key exposure, where
# the marker has the least contrast (docs/benchmarks.md): 120 m to 20 m, the
# sheet 5.7 to 34 px wide, with the circular distractors the tracker must
# reject (models/README.md gives the recipe that uses it).
name: training-far-concrete
seed: 61
trajectory:
  start_altitude_m: 120
  end_altitude_m: 20
  descent_speed_mps: 7
  offset_start_m: [{uniform: [-6, 6]}, {uniform: [-4, 4]}]
  offset_end_m: [{uniform: [-2, 2]}, {uniform: [-1, 1]}]
  yaw_deg: {uniform: [0, 360]}
  gimbal_pitch_deg: {normal: [0, 1]}
  gimbal_roll_deg: {normal: [0, 1]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: concrete
lighting:
  time_of_day: {choice: [morning, afternoon]}
  cloud_cover: {uniform: [0, 0.6]}
wind:
  mean_mps: {uniform: [2, 8]}
  direction_deg: {uniform: [0, 360]}
exposure:
  mode: key
sensor:
  noise: true
distractors:
  discs: {choice: [0, 1, 2, 3]}
  rings: {choice: [0, 1, 2]}
  decoys: {choice: [0, 1, 2]}
  poles: {choice: [0, 2]}
  paint_lines: {choice: [0, 2, 4]}
  area_radius_m: 12
