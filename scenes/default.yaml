# The default scene: a sunny afternoon descent from 50 m to 1 m over grass,
# at 6 m/s, 30 fps, seen by a DJI Phantom 4 camera (1280x720, 94 deg diagonal).
# Every field is optional; docs/scenes.md lists each one with its default.
name: default
seed: 1
camera:
  width: 1280
  height: 720
  fov_deg: 94
  fov_axis: diagonal
trajectory:
  start_altitude_m: 50
  end_altitude_m: 1
  descent_speed_mps: 6
  fps: 30
  offset_start_m: [1.5, -1.0]   # the drone starts a little off the marker
  offset_end_m: [0.1, 0.05]
  yaw_deg: 20
marker:
  x_m: 0
  y_m: 0
  yaw_deg: 35
ground:
  shape: plane
  texture: grass
lighting:
  time_of_day: afternoon        # 14:00
  date: "2017-07-15"
  latitude_deg: 37.5585         # Dongguk University, Seoul
  longitude_deg: 126.9986
  utc_offset_h: 9
  turbidity: 3
render:
  samples_per_pixel: 4
output:
  format: jpg                   # JPEG, quality 95, as the paper's VOC JPEGImages; png is lossless
