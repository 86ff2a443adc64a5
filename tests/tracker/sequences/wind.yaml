# Strong wind: 9 m/s mean with gusts, a poor gimbal: the marker wanders and
# blurs. 18 m to 13 m.
name: track-wind
seed: 106
trajectory: {start_altitude_m: 18, end_altitude_m: 13, descent_speed_mps: 5, offset_start_m: [1, 1], offset_end_m: [0.5, 0.5], yaw_deg: 300}
marker: {yaw_deg: 200}
ground: {texture: gravel}
lighting: {time_of_day: afternoon}
wind: {mean_mps: 9, direction_deg: 10, gust_mps: 2.5, gimbal_stabilization: 0.8}
exposure: {mode: auto}
