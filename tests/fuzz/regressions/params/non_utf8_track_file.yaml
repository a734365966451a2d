# `swiftlet sim track`: fly a recorded trajectory as the reference â€” by default the human-piloted
# UZH-FPV flight (indoor_forward_5, up to 4.7 m/s; tests/data/trajectory_uzhfpv), tracked by
# the MPC with the perception cost off (issue 04: position RMS <= 0.15 m). The trajectory is
# translated so its start sits take-off height above the start point; its heading is kept.
mission: track
vehicle_file: pampc_420g
duration_s: 40.0
controller:
  type: pampc
mpc:
  perception_weight: 0.0
  model:
    c_max_frac: 0.97          # 19.0 of pampc_420g's 19.6 m/sÂ²: the aggressive FPV track needs it
track:
  # A relative path is resolved against this file's folder (config/missions/).
  file: ../../tests/data/trajectory_uzhfpþÿÿÿÿÿÿÿv/indoor_forward_5_snapdragon_with_gt.txt
  start_s: 1.0
  track_s: 16.0
