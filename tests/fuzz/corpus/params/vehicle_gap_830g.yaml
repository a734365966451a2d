# Gap-traversal quadrotor of Appendix A (A.4.1): 830 g, 55 × 12 cm (largest length between
# propeller tips × height), RCTimer MT2830 motors, forward 180° fisheye camera. Rigid X frame:
# the arm model of E.12 with the arms fixed at π/4. 55 cm is the diagonal tip-to-tip span,
# 2·(√2·(l + b·sin π/4) + r_rot); along body y the vehicle is 44 cm wide, so it passes the 80 cm
# side of the gap with 18 cm to spare each side, and its 12 cm height the 28 cm side with 8 cm.
# Motors tilted 15° about their arms (A.4.1): ~3.7x the yaw authority for 3.4% of the thrust.
name: gap_830g
m_body_kg: 0.550          # frame centre, battery, Odroid-XU4, PX4, camera, TeraRanger
l_body_m: 0.12
h_body_m: 0.06
r_body_m: [0.0, 0.0, 0.0]
m_arm_kg: 0.020           # carbon profile
l_pivot_m: 0.03
b_arm_m: 0.1437
w_arm_m: 0.012
h_arm_m: 0.012
m_mot_kg: 0.045           # RCTimer MT2830
r_mot_m: 0.017
h_mot_m: 0.02
m_rot_kg: 0.005
r_rot_m: 0.0889           # 7" propeller
h_rot_m: 0.005
rotor_z_offset_m: 0.0
theta_rad: [0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483]
spin: [1.0, -1.0, 1.0, -1.0]
k_drag_m: 0.016
alpha_s: 0.03
f_min_N: 0.1
f_max_N: 6.5              # thrust/weight ≈ 3.2
motor_tilt_rad: 0.2617993877991494   # 15°
drag_linear_Nspm: [0.12, 0.12, 0.18]
servo_rate_radps: 6.0
servo_omega_n: 200.0
camera:                   # forward mvBlueFOX-MLC200w, 752×480, 180° lens (A.4.1)
  model: equidistant      # r = f·θ
  width_px: 752
  height_px: 480
  # f = 168 px puts the 180° image circle (radius f·π/2 = 264 px) across the whole 752 px width
  # and just beyond the 480 px height: the full 180° horizontally, where the gap swings while the
  # vehicle yaws, and ±82° vertically. Inscribing the circle in the height (f = 153 px) would show
  # the last 8° up and down too, for 9% less resolution on the gap (0.34°/px here).
  fx_px: 168.0
  fy_px: 168.0
  cx_px: 375.5            # image centre in OpenCV's pixel convention
  cy_px: 239.5
  fov_deg: 180.0
  p_BC_m: [0.06, 0.0, 0.0]  # lens 6 cm ahead of the body centre, on the front of the centre cross
  tilt_down_deg: 0.0      # forward
imu:                      # its IMU: noise densities (the simulator samples them)
  sigma_acc_noise: 0.02   # m/s²/√Hz
  sigma_gyro_noise: 0.002 # rad/s/√Hz
pose_sensor:              # its VIO-like pose source (the simulator draws its fixes from it)
  rate_hz: 30.0           # Hz
  latency_s: 0.020        # s, capture to delivery
  sigma_p_m: 0.005        # m, 1-sigma per axis
  sigma_q_rad: 0.005      # rad, 1-sigma per axis
