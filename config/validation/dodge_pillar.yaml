# App. C's closed-loop validation (`make campaign-latency`): the dodging quadrotor flies straight at
# a static pillar at dodge.speed_mps; a range oracle reports the pillar once its face is within
# pillar.range_m (s) of the vehicle's front, perception.added_latency_s later the avoidance sees it
# (App. C's tau, plus the graph's own ~1 ms) and side-steps with the time-optimal bang-bang of (C.6)
# at avoidance.evade.accel_mps2 (u) over r = r_o + r_v = 0.5 m. The model (C.9) says it avoids
# below v_bar = s / (tau + 2 sqrt(r/u)) and hits above; the campaign sweeps the speed.
mission: dodge
vehicle_file: dodge_860g
duration_s: 20.0
dodge:
  enabled: true
  detector: external
  scenario: fly_to_goal
  idle_s: 0.5
  takeoff_height_m: 1.5
  takeoff_time_s: 2.0
  settle_s: 0.5
  goal_offset_m: [30.0, 0.0, 0.0]
  speed_mps: 5.0
  ramp_s: 1.0
  final_hover_s: 0.5
perception:
  added_latency_s: 0.2
avoidance:
  method: evade
  tracker:
    max_age_s: 0.8         # above any added latency: a track's age counts from its detection's stamp
  evade:
    accel_mps2: 10.0
    vehicle_radius_m: 0.25
pillar:
  enabled: true
  p_W_m: [20.0, 0.0]       # on the line, 20 m from the start: cruising at any swept speed by then
  half_width_m: 0.25       # r_o
  vehicle_radius_m: 0.25   # r_v
  range_m: 4.0             # s
throw:
  count: 0
