# Close: 8 m to 4 m (the sheet is 86-171 px wide; large boxes go through
# Profile Checker v2 from about 4.5 m), afternoon.
name: track-close
seed: 102
trajectory: {start_altitude_m: 8, end_altitude_m: 3.6, descent_speed_mps: 4, offset_start_m: [0.8, 0.5], offset_end_m: [0.2, 0.1], yaw_deg: 200}
marker: {yaw_deg: 10}
ground: {texture: asphalt}
lighting: {time_of_day: afternoon, date: "2017-01-16", cloud_cover: 0.8}
wind: {mean_mps: 2, direction_deg: 100}
exposure: {mode: auto}            # the Phantom 4's auto shutter and ISO, as the paper's camera
