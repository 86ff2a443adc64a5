# Strong, gusty wind with a worn gimbal: the marker wanders, rotates and blurs.
name: stress-wind
seed: 101
trajectory:
  start_altitude_m: 80
  end_altitude_m: 5
  descent_speed_mps: 6
  yaw_deg: {uniform: [0, 360]}
marker:
  yaw_deg: {uniform: [0, 360]}
wind:
  mean_mps: 10
  gust_mps: 2.5
  direction_deg: {uniform: [0, 360]}
  gimbal_stabilization: 0.85
exposure: {mode: auto, rolling_shutter_s: 0.02}
sensor: {noise: true}
