# `swiftlet sim landing` (Appendix F): take off, explore the known area on a lawnmower path until
# the down camera sees the pad's AprilTag, track the moving platform (platform EKF, F.2.3; min-jerk
# candidates, F.2.4), descend matching its motion and stop the motors on the rangefinder (F.2.6).
# The sim renders the 752×480 down camera at 20 Hz with the real libapriltag detector in the loop.
# Vary the platform with --set platform.path=line|circle|figure8 --set platform.speed_mps=1..4.2.
vehicle_file: landing_1kg
duration_s: 90.0
landing:
  explore_height_m: 4.0
  area_lo_W: [-12.0, -12.0, 0.0]
  area_hi_W: [12.0, 12.0, 0.0]
  lawnmower_spacing_m: 5.0
  track_height_m: 1.5
platform:                 # line: along x at y = 4; circle: centre (-10+6·0, 4+6); figure-eight: lobes at y = 4 ± 6
  path: line
  speed_mps: 1.2
  start_W: [-10.0, 4.0, 0.0]
  heading_deg: 0.0
  radius_m: 6.0
imu:
  sigma_acc_noise: 0.02
  sigma_gyro_noise: 0.002
pose_sensor:
  rate_hz: 30.0
  latency_s: 0.020
  sigma_p_m: 0.01
  sigma_q_rad: 0.01
