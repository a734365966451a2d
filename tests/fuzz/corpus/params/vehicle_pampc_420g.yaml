# Perception-aware MPC quadrotor of Appendix B (B.5.1, Fig. B.3): 420 g take-off weight,
# thrust-to-weight ~2, 220 mm motor-to-motor diagonal, Qualcomm Snapdragon Flight board + ESC,
# forward-looking wide-FOV global-shutter camera tilted 45° down for VIO. Rigid X frame: the arm
# model of E.12 with the arms fixed at π/4; rotor axes at √2·l + b = 0.110 m from the centre.
# Part masses/dimensions are our estimates for the E.3.1 model; they sum to 420 g.
name: pampc_420g
m_body_kg: 0.276          # frame centre, Snapdragon Flight + ESC, 3S battery, camera
l_body_m: 0.08
h_body_m: 0.04
r_body_m: [0.0, 0.0, 0.0]
m_arm_kg: 0.008           # carbon arm
l_pivot_m: 0.03
b_arm_m: 0.067574         # 0.110 − √2·0.03: 220 mm motor to motor across the diagonal (B.5.1)
w_arm_m: 0.012
h_arm_m: 0.006
m_mot_kg: 0.024           # 22xx-class brushless motor
r_mot_m: 0.014
h_mot_m: 0.015
m_rot_kg: 0.004           # 5" two-blade propeller; adjacent tips 2.9 cm apart
r_rot_m: 0.0635
h_rot_m: 0.004
rotor_z_offset_m: 0.0
theta_rad: [0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483]  # X
spin: [1.0, -1.0, 1.0, -1.0]
k_drag_m: 0.014
alpha_s: 0.02             # small motors spin up faster than the foldable's 1806s
f_min_N: 0.05
f_max_N: 2.06             # 4 · 2.06 N / (0.42 kg · 9.81) ≈ 2.0 thrust-to-weight (B.5.1)
motor_tilt_rad: 0.0
drag_linear_Nspm: [0.06, 0.06, 0.10]
servo_rate_radps: 6.0     # no servos on this frame; unused
servo_omega_n: 200.0
camera:                   # the VIO camera: 752×480 global shutter, wide FOV: ~113°×88° as a pinhole
  width_px: 752
  height_px: 480
  fx_px: 250.0
  fy_px: 250.0
  cx_px: 376.0
  cy_px: 240.0
  p_BC_m: [0.05, 0.0, 0.0]
  tilt_down_deg: 45.0     # B.5.1: forward-looking, tilted down by 45°
imu:                      # its IMU: noise densities (the simulator samples them)
  sigma_acc_noise: 0.02   # m/s²/√Hz
  sigma_gyro_noise: 0.002 # rad/s/√Hz
pose_sensor:              # its VIO-like pose source (the simulator draws its fixes from it)
  rate_hz: 30.0           # Hz
  latency_s: 0.020        # s, capture to delivery
  sigma_p_m: 0.005        # m, 1-sigma per axis
  sigma_q_rad: 0.005      # rad, 1-sigma per axis
