# A short full occlusion: the drone flies sideways at 4 m/s behind a 4 m
# tall block standing 1.5 m from the marker; the block's top hides the whole
# sheet for about half a second, then the marker reappears.
name: track-occlusion
seed: 105
trajectory: {start_altitude_m: 7.6, end_altitude_m: 7.4, descent_speed_mps: 0.08, offset_start_m: [3, -5], offset_end_m: [3, -5], velocity_mps: [0, 4], yaw_deg: 90}
marker: {yaw_deg: 120}
ground: {texture: asphalt}
lighting: {time_of_day: afternoon}
boxes:
  - {x_m: 1.5, y_m: 0, size_m: [1.2, 1.6, 4.0], albedo: [0.45, 0.4, 0.35]}
exposure: {mode: auto}            # the Phantom 4's auto shutter and ISO, as the paper's camera
