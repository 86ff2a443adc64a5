# Paper preset (Table 5 of Nguyen et al. 2018): evening, far (50 m to 10 m),
# landing speed 6 m/s, autumn (fog comes with the camera-effects issue).
name: evening-far
seed: 31
trajectory:
  start_altitude_m: 50
  end_altitude_m: 10
  descent_speed_mps: 6
  offset_start_m: [{uniform: [-2, 2]}, {uniform: [-2, 2]}]
  offset_end_m: [{uniform: [-0.3, 0.3]}, {uniform: [-0.3, 0.3]}]
  yaw_deg: {uniform: [0, 360]}
  gimbal_pitch_deg: {normal: [0, 0.5]}
  gimbal_roll_deg: {normal: [0, 0.5]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: soil
lighting:
  time_of_day: evening
  date: "2017-09-22"
  cloud_cover: 0.0
