# `swiftlet sim pampc_hover_to_hover` (B.5.2, Fig. B.4/B.7): hover at p1, then a pose jump (a step
# of the reference) to p2 at the same height. The features (point of interest) lie ahead on the
# floor, in the image centre from p2 and 26° above it from p1 (45°-down camera): pitching forward
# to accelerate pushes them out at the top, so the perception-aware MPC pitches less and climbs
# instead. Baseline: --set mpc.perception_weight=0.
mission: pampc_hover_to_hover
vehicle_file: pampc_420g
duration_s: 20.0
controller:
  type: pampc
hover_to_hover:
  p1_W: [0.0, 0.0, 1.5]
  p2_W: [0.0, 3.0, 1.5]
  poi_W: [0.0, 4.5, 0.0]
  jump: step
  takeoff_time_s: 2.5
  settle_s: 1.5
  hold_s: 3.0
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 1.5707963267948966  # facing p2 and the features
mpc:
  model:
    c_max_frac: 0.87
    # Against a 3 m step the position cost dwarfs the default perception weights (20 on s, 2 on
    # s_dot): the MPC then still pitches ~38°. 25x on s and 2.5x on s_dot let the perception
    # objective shape the manoeuvre (B.5.2): ~27° pitch and ~0.5 m of climb.
    q_p: [500.0, 500.0, 5.0, 5.0]
position_controller:
  c_max_frac: 0.87
