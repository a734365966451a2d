# Dodging quadrotor of Appendix C/D (C.13.1): DJI F330 frame, Cobra CM2208 motors, 6" props, 50 cm
# tip-to-tip diagonal, ~860 g take-off weight, thrust/weight ≈ 3.5, a forward Insightness SEEM1
# event camera (QVGA, ~90° horizontal field of view); the outdoor variant of D.3.3 carries two
# SEEM1 with ~80° lenses in a vertical stereo pair, 15 cm apart. Rigid X frame: the arm model of
# E.12 with the arms fixed at π/4; 50 cm = 2·(√2·l + b + r_rot) (the F330's nominal 330 mm
# motor-to-motor diagonal with 6" props gives 48 cm; we keep the thesis' 50 cm).
name: dodge_860g
m_body_kg: 0.660          # centre plates, 4S battery, UpBoard / Jetson TX2, flight controller, cameras
l_body_m: 0.10
h_body_m: 0.06
r_body_m: [0.0, 0.0, 0.0]
m_arm_kg: 0.015           # F330 arm
l_pivot_m: 0.03
b_arm_m: 0.1314           # √2·0.03 + 0.1314 + 0.0762 = 0.25 m, half the diagonal
w_arm_m: 0.02
h_arm_m: 0.012
m_mot_kg: 0.031           # Cobra CM2208-2000
r_mot_m: 0.014
h_mot_m: 0.02
m_rot_kg: 0.004           # 6" three-bladed propeller
r_rot_m: 0.0762
h_rot_m: 0.005
rotor_z_offset_m: 0.0
theta_rad: [0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483]
spin: [1.0, -1.0, 1.0, -1.0]
k_drag_m: 0.014
alpha_s: 0.025            # small 6" rotors spin up fast
f_min_N: 0.1
f_max_N: 7.38             # 4 × 7.38 N = 3.5 × 0.86 kg × 9.81 m/s² (C.13.1)
motor_tilt_rad: 0.0
drag_linear_Nspm: [0.12, 0.12, 0.18]
servo_rate_radps: 6.0
servo_omega_n: 200.0
camera:                   # the SEEM1 also gives frames: the navigation camera is the mono event camera
  width_px: 320
  height_px: 240
  fx_px: 160.0            # 90° horizontal field of view: f = 160 / tan 45°
  fy_px: 160.0
  cx_px: 159.5
  cy_px: 119.5
  p_BC_m: [0.08, 0.0, 0.0]
  tilt_down_deg: 0.0
event_camera:
  mono:                   # C.13.1: one forward SEEM1, QVGA, ~90° hfov
    model: pinhole
    width_px: 320
    height_px: 240
    fx_px: 160.0          # 160 / tan(90°/2)
    fy_px: 160.0
    cx_px: 159.5
    cy_px: 119.5
    p_BC_m: [0.08, 0.0, 0.0]
    tilt_down_deg: 0.0
  stereo_top:             # D.3.3: the top camera of the vertical pair, ~80° hfov
    model: pinhole
    width_px: 320
    height_px: 240
    fx_px: 190.68         # 160 / tan(80°/2)
    fy_px: 190.68
    cx_px: 159.5
    cy_px: 119.5
    p_BC_m: [0.08, 0.0, 0.075]
    tilt_down_deg: 0.0
  stereo_baseline_m: 0.15 # the bottom camera sits 15 cm lower (D.3.3)
imu:                      # its IMU: noise densities (the simulator samples them)
  sigma_acc_noise: 0.02   # m/s²/√Hz
  sigma_gyro_noise: 0.002 # rad/s/√Hz
pose_sensor:              # its VIO-like pose source (the simulator draws its fixes from it)
  rate_hz: 30.0           # Hz
  latency_s: 0.020        # s, capture to delivery
  sigma_p_m: 0.005        # m, 1-sigma per axis
  sigma_q_rad: 0.005      # rad, 1-sigma per axis
