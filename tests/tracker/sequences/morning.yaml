# morning: 25 m to 20 m (27-34 px), the preset's time of day.
name: track-morning
seed: 111
trajectory: {start_altitude_m: 25, end_altitude_m: 20, descent_speed_mps: 5, offset_start_m: [-2, 1], offset_end_m: [-1.5, 0.8], yaw_deg: 135}
marker: {yaw_deg: 300}
ground: {texture: grass}
lighting: {time_of_day: morning, date: "2017-10-02"}

exposure: {mode: auto}            # the Phantom 4's auto shutter and ISO, as the paper's camera
