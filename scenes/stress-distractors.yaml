# Heavy clutter: circular targets, decoys without the wedge, poles, paint lines and a cover.
name: stress-distractors
seed: 101
trajectory:
  start_altitude_m: 60
  end_altitude_m: 2
  descent_speed_mps: 6
  offset_start_m: [{uniform: [-3, 3]}, {uniform: [-3, 3]}]
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: {choice: [concrete, asphalt]}
distractors:
  discs: {uniform: [3, 8]}
  rings: {uniform: [2, 5]}
  decoys: {uniform: [1, 4]}
  poles: {uniform: [2, 5]}
  paint_lines: {uniform: [2, 6]}
  covers: 1
  area_radius_m: 12
exposure: {mode: auto, rolling_shutter_s: 0.02}
sensor: {noise: true}
