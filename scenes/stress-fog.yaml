# Thick fog: 150 to 300 m visibility, 100 m down to 10 m.
name: stress-fog
seed: 101
trajectory:
  start_altitude_m: 100
  end_altitude_m: 10
  descent_speed_mps: 6
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
lighting:
  time_of_day: evening
  date: "2017-09-22"
  cloud_cover: 0.6
atmosphere:
  fog_visibility_m: {uniform: [150, 300]}
exposure: {mode: auto, rolling_shutter_s: 0.02}
sensor: {noise: true}
