# The closed-loop landing tests: an 8 m start over grass, 1.3 m off the
# marker, yawed 40 deg from it, a sunny afternoon with sensor noise.
name: short-landing
seed: 31
trajectory:
  start_altitude_m: 8
  offset_start_m: [1.0, -0.8]
  yaw_deg: 20
marker:
  yaw_deg: -20
ground:
  texture: grass
lighting:
  time_of_day: afternoon
  date: "2017-07-15"
sensor:
  noise: true
