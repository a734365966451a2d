# `swiftlet sim fold_gap --config config/validation/fold_gap_ceiling.yaml`: the issue's second
# gap, a square hole 30 cm wide in a ceiling 2.5 m up, smaller than every morphology's footprint
# but O's (23.5 cm): the mission climbs through it folded to O, moves clear of the frame and lands.
# --set fold_gap.force_morphology=X is the baseline that must hit the frame. The hole is above the
# vehicle, where neither of its cameras looks: the configured gap is flown (oracle).
mission: fold_gap
vehicle_file: foldable_580g
duration_s: 60.0
perception:
  mode: oracle
fold_gap:
  takeoff_height_m: 1.0
  approach_distance_m: 1.5
  exit_distance_m: 1.5
  traverse_speed_mps: 1.0
  selection:
    margin_m: 0.02
gap:
  center_W: [0.0, 0.0, 2.5]
  roll_deg: 0.0
  pitch_deg: 90.0    # the plane horizontal: a hole in a ceiling
  width_m: 0.30
  height_m: 0.30
  frame_border_m: 0.30
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
