# A decoy (the marker's rings without the direction wedge, marker size) and a
# white disc 3 m away (section 4.2.3 of the paper): the track must stay on
# the marker. 20 m to 15 m.
name: track-decoy
seed: 104
trajectory: {start_altitude_m: 20, end_altitude_m: 15, descent_speed_mps: 5, offset_start_m: [1, 0], offset_end_m: [0.5, 0], yaw_deg: 0}
marker: {yaw_deg: 45}
ground: {texture: grass}
lighting: {time_of_day: afternoon}
decals:
  - {kind: decoy, x_m: -3.0, y_m: 0.5, radius_m: 0.5, yaw_deg: 45}
  - {kind: disc, x_m: 2.5, y_m: 2.5, radius_m: 0.5}
exposure: {mode: auto}            # the Phantom 4's auto shutter and ISO, as the paper's camera
