# `swiftlet sim fold_gap --config config/validation/fold_gap_floor.yaml`: the horizontal gap as
# the thesis flew it, seen by the down camera (E.4.1: the foldable's down camera detected the
# horizontal gap): a square hole 30 cm wide in a floor 1.5 m up, smaller than every morphology's
# footprint but O's (23.5 cm). The vehicle climbs beside it to 3 m, moves over it, measures it from
# 1.5 m above (the gap detector with measure_size), folds to O, descends through it, unfolds below,
# moves clear of the floor and lands. --set fold_gap.force_morphology=X must hit the frame.
mission: fold_gap
vehicle_file: foldable_580g
duration_s: 60.0
perception:
  mode: camera
fold_gap:
  takeoff_height_m: 3.0
  approach_distance_m: 1.5
  exit_distance_m: 1.0
  traverse_speed_mps: 1.0
  from_above: true
  selection:
    margin_m: 0.015  # O is predicted to clear the 30 cm hole by 2.1 cm a side; measured 0.2 mm short, by 1.96 cm
gap:
  center_W: [2.5, 0.0, 1.5]
  roll_deg: 0.0
  pitch_deg: 90.0    # the plane horizontal: a hole in a floor
  width_m: 0.30
  height_m: 0.30
  frame_border_m: 0.30
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
