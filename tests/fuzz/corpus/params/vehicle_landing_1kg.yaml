# Landing quadrotor of Appendix F (F.3.3): DJI F450 frame (450 mm motor-to-motor diagonal),
# ~1 kg take-off weight, thrust/weight ≈ 1.85, downward-looking 752×480 global-shutter camera
# (MatrixVision Bluefox class) and a downward TeraRanger-like rangefinder. Rigid X frame: the arm
# model of E.12 with the arms at π/4 and √2·l + b = 0.225 m (half the diagonal).
name: landing_1kg
m_body_kg: 0.620          # centre plate, 3S battery, onboard computer, PX4, camera, rangefinder
l_body_m: 0.14
h_body_m: 0.07
r_body_m: [0.0, 0.0, 0.0]
m_arm_kg: 0.030           # F450 arm
l_pivot_m: 0.04
b_arm_m: 0.1684
w_arm_m: 0.03
h_arm_m: 0.02
m_mot_kg: 0.055           # 2212-class 920 KV
r_mot_m: 0.014
h_mot_m: 0.025
m_rot_kg: 0.010           # 10" propeller
r_rot_m: 0.127
h_rot_m: 0.006
rotor_z_offset_m: 0.0
theta_rad: [0.7853981633974483, 0.7853981633974483, 0.7853981633974483, 0.7853981633974483]
spin: [1.0, -1.0, 1.0, -1.0]
k_drag_m: 0.016
alpha_s: 0.04
f_min_N: 0.1
f_max_N: 4.54             # 4 × 4.54 N = 1.85 × 1 kg × 9.81 m/s² (F.3.3)
motor_tilt_rad: 0.0
drag_linear_Nspm: [0.20, 0.20, 0.30]
servo_rate_radps: 6.0
servo_omega_n: 200.0
camera:                   # looking down (F.2.2); image top = vehicle front
  width_px: 752
  height_px: 480
  # A wide lens, ~115° × 90° field of view (mvBlueFOX with a ~2.5 mm lens): at 4.2 m/s the pad
  # turns away faster than the vehicle can re-centre it, and the 74° vertical view of f = 320 px
  # lost it (figure-eight at 4.2 m/s: 50 % -> 90+ % landed). The 1.2 m tag still spans 48 px from
  # the 6 m exploration height (libapriltag at decimate 3 needs ~34 px).
  fx_px: 240.0
  fy_px: 240.0
  cx_px: 376.0
  cy_px: 240.0
  p_BC_m: [0.0, 0.0, -0.05]
  tilt_down_deg: 90.0
imu:                      # its IMU: noise densities (the simulator samples them)
  sigma_acc_noise: 0.02   # m/s²/√Hz
  sigma_gyro_noise: 0.002 # rad/s/√Hz
pose_sensor:              # its VIO-like pose source (the simulator draws its fixes from it)
  rate_hz: 30.0           # Hz
  latency_s: 0.020        # s, capture to delivery
  sigma_p_m: 0.01         # m, 1-sigma per axis
  sigma_q_rad: 0.01       # rad, 1-sigma per axis
