# `swiftlet sim hover`: take off, hold a waypoint, land. Noisy IMU and a 30 Hz VIO-like pose
# with 20 ms latency feed the EKF; the position controller and the 1 kHz body-rate LQR fly.
mission: hover
vehicle_file: foldable_580g
duration_s: 40.0
hover:
  idle_s: 1.0
  takeoff_height_m: 1.5
  takeoff_time_s: 3.0
  waypoint_offset_m: [0.0, 0.0, 0.0]
  transfer_time_s: 3.0
  hover_time_s: 10.0
  land_time_s: 3.0
plant:
  p0_W: [0.0, 0.0, 0.0]
  yaw0_rad: 0.0
