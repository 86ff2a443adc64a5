# Far-range training descents in the paper's foggy evening (visibility
# 300-600 m, as scenes/evening-far.yaml) from 80 m to 20 m over soil and
# every other ground, with the circular look-alikes the tracker must reject
# (models/README.md gives the recipe that uses it).
name: training-far-fog
seed: 64
trajectory:
  start_altitude_m: 80
  end_altitude_m: 20
  descent_speed_mps: 6
  offset_start_m: [{uniform: [-6, 6]}, {uniform: [-4, 4]}]
  offset_end_m: [{uniform: [-2, 2]}, {uniform: [-1, 1]}]
  yaw_deg: {uniform: [0, 360]}
  gimbal_pitch_deg: {normal: [0, 0.5]}
  gimbal_roll_deg: {normal: [0, 0.5]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: {choice: [soil, grass, asphalt, concrete]}
lighting:
  time_of_day: evening
  date: "2017-09-22"
  cloud_cover: {uniform: [0, 0.5]}
wind:
  mean_mps: {uniform: [2, 8]}
  direction_deg: {uniform: [0, 360]}
exposure:
  mode: auto
  rolling_shutter_s: 0.02
sensor:
  noise: true
atmosphere:
  fog_visibility_m: {uniform: [300, 600]}
distractors:
  discs: {choice: [0, 1, 2]}
  rings: {choice: [0, 1, 2]}
  decoys: {choice: [0, 1, 2]}
  paint_lines: {choice: [0, 2]}
  area_radius_m: 10
