# `swiftlet sim pampc_circle` (B.5.2, circular flight): take off, fly laps of a circle around a
# pile of boxes whose feature centroid is the point of interest, the reference heading facing it,
# with the perception-aware MPC (B.4) on the pampc_420g quadrotor (camera 45° down). The room is
# otherwise poor of texture: the VIO tracks the boxes (and the take-off pad) or degrades.
# Vary the speed with --set circle.speed_mps=V (1..3); the perception-unaware baseline is
# --set mpc.perception_weight=0.
mission: pampc_circle
vehicle_file: pampc_420g
duration_s: 30.0
controller:
  type: pampc
circle:
  poi_W: [0.0, 0.0, 0.3]
  radius_m: 2.0
  height_m: 1.5
  speed_mps: 3.0
  laps: 1
  ramp_s: 1.5
  takeoff_time_s: 2.5
  settle_s: 1.0
  final_hover_s: 0.5
plant:
  p0_W: [2.0, 0.0, 0.0]
  yaw0_rad: 3.141592653589793   # facing the point of interest
mpc:
  model:
    c_max_frac: 0.87            # 17.1 of pampc_420g's 19.6 m/s²: keep torque authority (T/W ~2)
position_controller:            # the fallback
  c_max_frac: 0.87
