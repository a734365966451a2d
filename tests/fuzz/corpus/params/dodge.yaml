# `swiftlet sim dodge` (App. D): the 860 g dodging quadrotor hovers (or, with
# dodge.scenario=fly_to_goal, flies to a goal 8 m ahead at 1.5 m/s) while balls are thrown at it
# from 4 m ahead; its forward event camera sees them, the asynchronous detector finds them per
# event packet and the potential-field avoidance dodges. dodge.enabled=false is the baseline: the
# same throws, no avoidance. event_camera.stereo=true flies the vertical stereo rig (D.3.3).
mission: dodge
vehicle_file: dodge_860g
duration_s: 20.0
dodge:
  enabled: true
  scenario: hover
  idle_s: 0.5
  takeoff_height_m: 1.5
  takeoff_time_s: 2.0
  settle_s: 0.5
  hover_s: 5.0
  goal_offset_m: [8.0, 0.0, 0.0]
  speed_mps: 1.5
  ramp_s: 0.5
  final_hover_s: 1.0
event_detector:
  obstacle_size_m: 0.20    # the thrown ball's diameter: monocular depth from its known size (D.7)
  max_depth_m: 5.0         # D.3.4 cut at 1.5 m on its SEEM1; our emulated camera sees the ball from its launch at 4 m
avoidance:
  field:
    k_r0: 1.5              # the tuning of tests/unit/planning (1.0) on the thesis' 0.1 s lag; the flown
                           # vehicle lags more: 20 seeds at 7 m/s with 1.0 / 2.0 m hit 3 of 18, 1.5 / 3.0 m 0
    eta0_m: 5.0            # the field from the first detection (balls launch 4 m away; with 3.0 m a 10 m/s
                           # ball flies 60 ms of its 400 ms before it repels at all)
    direction: away        # off the ball's line of flight, not around it (D.16, `cross`). Hits per 3 throws x
                           # 10 seeds (8 where marked), cross / 3.0 m, cross / 5.0 m, away / 3.0 m, away / 5.0 m:
                           # hover 10 m/s 16, 4 (8 seeds), 5 (8 seeds), 5 (seeds 1-8: 4); hover 7 m/s 1, 2, -, 2;
                           # fly-to-goal 10 m/s 17, 8, -, 4. Hovering, eta_0 makes the difference; flying to
                           # a goal, the direction too
event_camera:
  dt_max_s: 0.001          # a render at least every millisecond: events reach the detector <= 1 ms old, as a driver's packets
  dt_min_s: 0.00025        # at most 4 renders per ms: over 6 seeds at 7 m/s, 0.1 ms (ESIM's fidelity) hit 0 of 18
                           # throws at 40 s per run, 0.25 ms 1 of 18 at 16 s, 0.5 ms 4 of 18 at 9 s
throw:
  count: 3
  object: ball
  speed_mps: 7.0
  first_s: 3.5             # the hover has begun (idle 0.5 + take-off 2 + settle 0.5 s)
  interval_s: 1.5
  distance_m: 4.0
  elevation_deg: 10.0
  azimuth_deg: 0.0
  azimuth_spread_deg: 15.0
  lead: true               # flying to the goal, aim where the vehicle will be
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
