# Paper preset (Table 5 of Nguyen et al. 2018): morning, close (10 m to 1 m),
# landing speed 4 m/s, spring, sunny.
name: morning-close
seed: 12
trajectory:
  start_altitude_m: 10
  end_altitude_m: 1
  descent_speed_mps: 4
  offset_start_m: [{uniform: [-2, 2]}, {uniform: [-2, 2]}]
  offset_end_m: [{uniform: [-0.3, 0.3]}, {uniform: [-0.3, 0.3]}]
  yaw_deg: {uniform: [0, 360]}
  gimbal_pitch_deg: {normal: [0, 0.5]}
  gimbal_roll_deg: {normal: [0, 0.5]}
marker:
  yaw_deg: {uniform: [0, 360]}
ground:
  texture: grass
lighting:
  time_of_day: morning
  date: "2017-04-14"
  cloud_cover: 0.0
wind:
  mean_mps: 1.4                 # Table 5
  direction_deg: {uniform: [0, 360]}
exposure:
  mode: auto                    # the Phantom 4's auto shutter (8 s .. 1/8000 s) and ISO (100 .. 3200)
  rolling_shutter_s: 0.02
sensor:
  noise: true
