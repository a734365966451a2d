# `swiftlet sim gap`: take off, plan the traverse of an inclined 80 × 28 cm gap (A.2.1–A.2.2,
# v0,max = 3 m/s, d_min = 0.25 m) and the approach to it (A.2.3–A.2.5), fly it with replanning,
# pass the gap ballistically and recover to hover (A.2.6). Perception: camera (A.3.1) — the gap
# detector on the rendered 180° fisheye at 30 Hz gives the pose relative to the gap, fused with
# the IMU; during approach and traverse nothing else; the 30 Hz VIO-like pose stands for the
# down-looking sensors of take-off, hover and recovery. --set perception.mode=oracle: the VIO-like
# pose all along. Vary the gap with --set gap.roll_deg=R --set gap.pitch_deg=P.
mission: gap
vehicle_file: gap_830g
duration_s: 30.0
perception:
  mode: camera
  camera_rate_hz: 30.0
gap:
  center_W: [3.5, 0.0, 2.0]
  roll_deg: 30.0
  pitch_deg: 0.0
  width_m: 0.80
  height_m: 0.28
gap_mission:
  hover_W: [0.0, 0.0, 1.8]
  takeoff_time_s: 3.0
  settle_s: 1.5
  transfer_time_s: 2.5
  start_settle_s: 1.0
  recover_time_s: 1.5
  final_hover_s: 2.0
  traverse:
    v0_max_mps: 3.0
    d_min_m: 0.25
  approach:
    # Plan within what the controller commands (max_rate_radps below), and stop replanning in the
    # last 0.3 s: corrections that late demand jerks the vehicle cannot follow (A.5.1).
    replan_min_duration_s: 0.3
    limits:
      omega_max_radps: 8.0
position_controller:
  c_max_frac: 0.83          # 25.1 of gap_830g's 30.3 m/s² (4 x 6.5 N tilted 15° on 0.83 kg)
  k_p: [10.0, 10.0, 12.0]
  k_v: [5.0, 5.0, 6.0]
  k_tilt: 12.0
  max_rate_radps: 15.0
  max_tilt_rad: 1.2
