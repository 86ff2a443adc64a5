# No marker, only look-alikes (section 4.2.3 of the paper): a white ring, a
# white disc and a decoy (the marker's rings without the direction wedge) near
# the image centre, over concrete, 90 m to 30 m (the decoy 8-23 px), one frame
# in five of a 7 m/s descent. No box may be output for long.
name: track-look-alikes
seed: 106
trajectory: {start_altitude_m: 90, end_altitude_m: 30, descent_speed_mps: 7, fps: 6, yaw_deg: 20}
marker: {enabled: false}
ground: {texture: concrete}
lighting: {time_of_day: afternoon}
decals:
  - {kind: ring, x_m: 2.0, y_m: 1.0, radius_m: 0.6, inner_ratio: 0.67}
  - {kind: disc, x_m: -2.5, y_m: 1.5, radius_m: 0.5}
exposure: {mode: auto}
