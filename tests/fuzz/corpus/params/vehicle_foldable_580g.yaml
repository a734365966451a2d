# Foldable quadrotor of Appendix E (E.4.1): 580 g take-off weight, 47 cm tip-to-tip diagonal in X,
# 5" three-blade props on Gemfan 1806 2300KV motors, four servo-driven arms (~170° range).
# Part masses/dimensions are our estimates for the E.3.1 model; they sum to 580 g and place the
# rotor axes so that the X diagonal is 47 cm tip to tip: sqrt(2)·l + b + r_rot = 0.235 m, with the
# pivots 2l = 10.8 cm apart so that the parallel arms of H and T overlap their propellers by 30 %
# of the radius, as E.4.2 reports.
name: foldable_580g
m_body_kg: 0.446          # frame centre, battery, Snapdragon, servos (65 g of morphing hardware, E.4.1)
l_body_m: 0.09
h_body_m: 0.04
r_body_m: [0.0, 0.0, 0.0]
m_arm_kg: 0.010
l_pivot_m: 0.054
b_arm_m: 0.0951
w_arm_m: 0.015
h_arm_m: 0.008
m_mot_kg: 0.019           # Gemfan M1806L
r_mot_m: 0.0115
h_mot_m: 0.015
m_rot_kg: 0.0045          # 5" three-blade propeller
r_rot_m: 0.0635
h_rot_m: 0.005
rotor_z_offset_m: 0.01    # adjacent props 2 cm apart vertically (E.2)
theta_rad: [0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483]  # X
spin: [1.0, -1.0, 1.0, -1.0]
k_drag_m: 0.016
alpha_s: 0.03
f_min_N: 0.05
f_max_N: 4.0              # thrust/weight ≈ 2.8
motor_tilt_rad: 0.0
drag_linear_Nspm: [0.10, 0.10, 0.15]
servo_rate_radps: 6.0     # HS-5070MH: ~0.1 s per 60° at 7.4 V
servo_omega_n: 200.0
theta_min_rad: 0.0        # servo range [0, pi]: H's 0 and O's pi (the thesis: ~170°)
theta_max_rad: 3.141592653589793
overlap_loss_rotor: 0.73  # E.4.2: the lower propeller loses ~5 % at a 30 %-of-radius overlap
overlap_loss_body: 1.0    # O: the frame stops the downwash over it
camera:                   # looking down (`tour`'s pad detection); image top = vehicle front
  # The Snapdragon Flight board's VGA global-shutter camera (E.4.1). The real one is tilted 45°
  # for VIO; ours looks straight down, as the landing's blind end needs the pad below the vehicle.
  # A wide lens (~106° x 90°): the 1.2 m tag spans 58 px from the 5 m exploration height.
  width_px: 640
  height_px: 480
  fx_px: 240.0
  fy_px: 240.0
  cx_px: 320.0
  cy_px: 240.0
  p_BC_m: [0.0, 0.0, -0.03]
  tilt_down_deg: 90.0
forward_camera:           # looking ahead (fold_gap's gap detection in camera mode)
  # The Snapdragon Flight board's forward camera (E.4.1: it detected the vertical gap), as a
  # 640x480 pinhole with a ~90° horizontal view; the gap's 10 cm band is 21 px wide from 1.5 m.
  width_px: 640
  height_px: 480
  fx_px: 320.0
  fy_px: 320.0
  cx_px: 319.5
  cy_px: 239.5
  p_BC_m: [0.05, 0.0, 0.0]
  tilt_down_deg: 0.0
imu:                      # its IMU: noise densities (the simulator samples them)
  sigma_acc_noise: 0.02   # m/s²/√Hz
  sigma_gyro_noise: 0.002 # rad/s/√Hz
pose_sensor:              # its VIO-like pose source (the simulator draws its fixes from it)
  rate_hz: 30.0           # Hz
  latency_s: 0.020        # s, capture to delivery
  sigma_p_m: 0.01         # m, 1-sigma per axis
  sigma_q_rad: 0.01       # rad, 1-sigma per axis
