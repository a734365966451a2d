# `swiftlet sim fold_gap --config config/validation/fold_gap_prior.yaml`: the gap is not where, nor
# as large as, the flight is told. `gap.*` says a 50 cm window at (3, 0, 1.5), wide enough for X
# (37 cm span); the world's is 30 cm wide, 15 cm to the left, 10 cm higher and turned 5° more
# (`gap_truth.*`, sim only). In camera mode (this file) the forward camera measures it, the
# mission folds to H and passes through the real one; --set perception.mode=oracle trusts the
# configuration, stays in X and hits the frame.
mission: fold_gap
vehicle_file: foldable_580g
duration_s: 60.0
perception:
  mode: camera
fold_gap:
  takeoff_height_m: 1.0
  approach_distance_m: 1.5
  exit_distance_m: 1.5
  traverse_speed_mps: 1.0
  selection:
    margin_m: 0.02
gap:
  center_W: [3.0, 0.0, 1.5]
  roll_deg: 90.0
  pitch_deg: 0.0
  width_m: 0.80
  height_m: 0.50
  frame_border_m: 0.30
gap_truth:
  offset_W_m: [0.1, 0.15, 0.10]
  roll_offset_deg: 5.0
  height_m: 0.30
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
