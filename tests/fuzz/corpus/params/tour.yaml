# `swiftlet sim tour`: every mode in one flight (issue 09). The foldable drone takes off, flies to
# a window 30 cm wide (narrower than its 37 cm X span; fold_gap.yaml's), chooses and folds into
# the morphology that clears it (H), flies through, unfolds, climbs to explore the area beyond it,
# finds the pad on a platform driving a circle at 1.2 m/s with its down camera, tracks it and
# lands on it. --set tour.fold_gap.force_morphology=X is the baseline that must hit the frame.
mission: tour
vehicle_file: foldable_580g
duration_s: 120.0
tour:
  fold_gap:
    takeoff_height_m: 1.0
    approach_distance_m: 1.5
    exit_distance_m: 1.5
    traverse_speed_mps: 1.0
    selection:
      margin_m: 0.02
  landing:
    explore_height_m: 5.0
    area_lo_W: [6.0, -8.0, 0.0]     # beyond the gap: the platform's circle stays inside
    area_hi_W: [22.0, 8.0, 0.0]
    lawnmower_spacing_m: 8.0
    track_height_m: 1.5
    descent_speed_mps: 1.0
    planner:
      horizon_s: 5.0
      near_horizon_s: 3.0
      max_tilt_deg: 30.0
      time_weight: 2000.0
      limits:
        f_max_mps2: 15.0
    platform_ekf:
      sigma_z_m: 0.02
      sigma_omega_rw: 0.1
      maneuver_sigma_omega_rw: 5.0
gap:
  center_W: [3.0, 0.0, 1.5]
  roll_deg: 90.0     # the long side vertical: a window
  pitch_deg: 0.0
  width_m: 0.80
  height_m: 0.30
  frame_border_m: 0.30
platform:            # a circle of 5 m about (14, 0), start and heading jittered per seed
  path: circle
  speed_mps: 1.2
  start_W: [14.0, -5.0, 0.0]
  start_jitter_m: 2.0
  heading_jitter_deg: 30.0
  heading_deg: 0.0
  radius_m: 5.0
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
position_controller:
  drag_feedforward: true
