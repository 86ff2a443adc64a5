# Far-distance stress: 120 m down to 10 m, where the sheet is 5.7 px wide at the start.
name: stress-altitude
seed: 101
trajectory:
  start_altitude_m: 120
  end_altitude_m: 10
  descent_speed_mps: 7
  offset_start_m: [{uniform: [-5, 5]}, {uniform: [-5, 5]}]
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: {choice: [grass, concrete, asphalt]}
lighting:
  time_of_day: afternoon
exposure: {mode: auto, rolling_shutter_s: 0.02}
sensor: {noise: true}
