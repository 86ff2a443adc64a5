# Far, a 70 m start: 70 m to 64 m (the sheet is 9.8-10.7 px wide), afternoon, light wind.
name: track-far70
seed: 101
trajectory: {start_altitude_m: 70, end_altitude_m: 64, descent_speed_mps: 6, offset_start_m: [3, -2], offset_end_m: [2.5, -1.5], yaw_deg: 20}
marker: {yaw_deg: 70}
ground: {texture: concrete}
lighting: {time_of_day: afternoon, date: "2017-07-14"}
wind: {mean_mps: 2, direction_deg: 40}
exposure: {mode: auto}            # the Phantom 4's auto shutter and ISO, as the paper's camera
