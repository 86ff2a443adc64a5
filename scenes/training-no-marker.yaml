# Hard negatives: no marker, only what looks like one (white discs, rings,
# decoys without the wedge, paint lines and pole shadows), 120 m to 5 m over
# every ground.
name: training-no-marker
seed: 63
trajectory:
  start_altitude_m: 120
  end_altitude_m: 5
  descent_speed_mps: 7
  offset_start_m: [{uniform: [-4, 4]}, {uniform: [-4, 4]}]
  yaw_deg: {uniform: [0, 360]}
marker:
  enabled: false
ground:
  texture: {choice: [grass, asphalt, concrete]}
lighting:
  time_of_day: {choice: [morning, afternoon, evening]}
exposure:
  mode: {choice: [key, auto]}
sensor:
  noise: true
distractors:
  discs: {uniform: [2, 6]}
  rings: {uniform: [1, 4]}
  decoys: {uniform: [1, 4]}
  poles: {uniform: [0, 4]}
  paint_lines: {uniform: [1, 5]}
  area_radius_m: 10
