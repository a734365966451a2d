# `swiftlet sim pampc_darkness` (B.5.2, Fig. B.8/B.9): a dark room with two light spots on the
# floor, the only features the VIO can track, and a cardboard wall between them. The vehicle flies
# a rectangle through four waypoints without a heading reference; the point of interest is the
# spot nearer the reference ahead, so the perception-aware MPC turns the vehicle to keep it in
# view, first one spot, then the one behind the wall. Out of view for lost_after_s, VIO is lost.
# Baseline: --set mpc.perception_weight=0 (the heading then stays where it was).
mission: pampc_darkness
vehicle_file: pampc_420g
duration_s: 40.0
controller:
  type: pampc
darkness:
  corner_W: [0.0, 0.0, 1.5]
  sides_m: [4.0, 3.0]
  corner_m: 1.0
  speed_mps: 1.5
  laps: 1
  spot_a_W: [3.0, 1.5, 0.0]
  spot_b_W: [1.0, 1.5, 0.0]
  wall_from_W: [2.0, 0.9, 0.0]
  wall_to_W: [2.0, 2.1, 0.0]
  wall_height_m: 1.0
  takeoff_time_s: 2.5
  settle_s: 1.5
  final_hover_s: 0.5
plant:
  p0_W: [2.0, 0.0, 0.0]
  yaw0_rad: 1.0                 # towards spot A
mpc:
  model:
    c_max_frac: 0.87
position_controller:
  c_max_frac: 0.87
