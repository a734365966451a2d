# `swiftlet sim landing` (Appendix F): take off, explore the known area on a lawnmower path until
# the down camera sees the pad's AprilTag, track the moving platform (platform EKF, F.2.3; min-jerk
# candidates, F.2.4), descend matching its motion and stop the motors on the rangefinder (F.2.6).
# The sim renders the 752×480 down camera at 20 Hz with the real libapriltag detector in the loop.
# Vary the platform with --set platform.path=line|circle|figure8 --set platform.speed_mps=1..4.2.
mission: landing
vehicle_file: landing_1kg
duration_s: 90.0
landing:
  explore_height_m: 6.0     # footprint ~14 m across-track × 9 m along-track at fx = 320 px
  area_lo_W: [-18.0, -12.0, 0.0]   # the vehicle starts at the origin
  area_hi_W: [6.0, 12.0, 0.0]
  lawnmower_spacing_m: 10.0
  track_height_m: 1.5
  descent_speed_mps: 1.0    # the last, blind part of the descent is short: a turning pad drifts less
  planner:
    horizon_s: 5.0         # approaching: long candidates, urged on by the time weight
    near_horizon_s: 3.0    # above the pad
    max_tilt_deg: 30.0      # the wide lens keeps the pad in view; a 4.2 m/s turn needs 17°
    time_weight: 2000.0
    limits:
      f_max_mps2: 15.0      # T/W 1.85 gives 18.1 m/s²; keep a margin for the controller
  platform_ekf:
    sigma_z_m: 0.02                 # detections are within 1 cm of the truth from 1 to 6 m (/detection)
    sigma_omega_rw: 0.1             # steady turns and lines
    maneuver_sigma_omega_rw: 5.0    # the figure-eight flips its turn rate at the crossing (IMM)
platform:                 # from (-12, 0) along +x: line; circle about (-12, 6); figure-eight lobes about (-12, ±6)
  path: line
  speed_mps: 1.2
  start_W: [-12.0, 0.0, 0.0]
  start_jitter_m: 3.0     # per seed: start within 3 m, heading within ±30°
  heading_jitter_deg: 30.0
  heading_deg: 0.0
  radius_m: 6.0
position_controller:
  drag_feedforward: true    # 0.14 m of lag at 4.2 m/s without it
  c_max_frac: 1.0           # landing_1kg has T/W 1.85 (18.2 m/s²): every bit of it to chase the pad
