# `swiftlet sim fold_hover`: App. E's hover flights (E.4.3, Table E.1). Take off in X, then fold in
# the air to each morphology and hover 60 s in it, unfold to X and land. Noisy IMU and the 30 Hz
# VIO-like pose with 20 ms latency (the thesis flew these without motion capture); the rate loop
# re-solves the LQR (E.10) at every small step of each transition (E.3.2).
mission: fold_hover
vehicle_file: foldable_580g
duration_s: 360.0
fold_hover:
  sequence: "X T H O random"
  hold_s: 60.0
  transition_s: 3.0
  idle_s: 1.0
  takeoff_height_m: 1.5
  takeoff_time_s: 3.0
  land_time_s: 3.0
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
