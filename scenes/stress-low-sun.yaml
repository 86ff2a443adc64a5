# Low sun (about 5 deg up): long shadows of poles across the marker, dim light, long shutters.
name: stress-low-sun
seed: 101
trajectory:
  start_altitude_m: 60
  end_altitude_m: 3
  descent_speed_mps: 6
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
lighting:
  date: "2017-09-22"
  local_time: "18:00"
distractors:
  poles: 4
  area_radius_m: 6
  clearance_m: 1.0
exposure: {mode: auto, rolling_shutter_s: 0.02}
sensor: {noise: true}
