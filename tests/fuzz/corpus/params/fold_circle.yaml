# `swiftlet sim fold_circle`: App. E's transitions in dynamic flight (E.4.3): laps of a 1.5 m
# radius circle at 1.5 m height and 2 m/s, flown by the position controller, folding X -> T -> H
# -> O one every 4 s while flying; unfold to X in the final hover. Success: every transition done
# without leaving 0.3 m of the circle.
mission: fold_circle
vehicle_file: foldable_580g
duration_s: 60.0
fold_circle:
  sequence: "T H O"
  interval_s: 4.0
  transition_s: 1.5
  circle:
    poi_W: [0.0, 0.0, 0.3]
    radius_m: 1.5
    height_m: 1.5
    speed_mps: 2.0
    laps: 4
    ramp_s: 1.5
    final_hover_s: 3.0
plant:
  p0_W: [1.5, 0.0, 0.0]
  yaw0_rad: 3.141592653589793
