# `swiftlet sim fold_gap`: App. E.4.4's gap squeeze. A window 30 cm wide and 80 cm tall, narrower
# than the X span (37 cm tip to tip) and wider than H's (23.5 cm): the mission chooses the smallest
# change of morphology that clears it with 2 cm on every side (H), folds, flies through at 1 m/s,
# unfolds and lands. The forward camera measures the gap's position, orientation and size at the
# approach point (the gap detector with measure_size; `gap.*` only says where to look);
# --set perception.mode=oracle plans with the configuration instead. The ceiling hole of the issue
# is config/validation/fold_gap_ceiling.yaml, a gap the configuration misplaces and misjudges
# config/validation/fold_gap_prior.yaml. --set fold_gap.force_morphology=X must hit the frame.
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
  roll_deg: 90.0     # the long side vertical: a window
  pitch_deg: 0.0
  width_m: 0.80      # tall
  height_m: 0.30     # narrow
  frame_border_m: 0.30
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
