// SPDX-License-Identifier: Apache-2.0
// The physical description of a vehicle (config/vehicles/*.yaml): parts for the CoG/inertia model
// of E.3.1, the arm geometry of E.12, rotors and motors (E.5), limits and drag. Both the plant
// (sim/) and the controllers (pipelines/control) read it; each derives what it needs.
#pragma once
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "core/msg/camera.hpp"
#include "core/msg/event_camera_rig.hpp"
#include "core/msg/gravity.hpp"
#include "core/msg/imu_noise.hpp"
#include "core/msg/pose_sensor_spec.hpp"

namespace swiftlet::msg {

// Rotor i sits at the tip of arm i. Arm i turns about body z at its pivot; with the pivot offset
// l and arm length b the rotor positions follow E.12 (rotors 1..4 = front-left, front-right,
// rear-right, rear-left; theta = pi/4 is the X configuration):
//   r_1 = ( l + b cos t1,  l + b sin t1)   r_2 = ( l + b sin t2, -l - b cos t2)
//   r_3 = (-l - b cos t3, -l - b sin t3)   r_4 = (-l - b sin t4,  l + b cos t4)
struct VehicleDescription {
  std::string name;
  // Central body: box l_body x l_body x h_body (E.3.1), its CoG offset from the geometric centre.
  double m_body_kg = 0.4;
  double l_body_m = 0.1;
  double h_body_m = 0.05;
  Eigen::Vector3d r_body_m = Eigen::Vector3d::Zero();
  // Arms: cuboids of length b, width w, height h; pivots at (±l, ±l).
  double m_arm_kg = 0.01;
  double l_pivot_m = 0.05;
  double b_arm_m = 0.12;
  double w_arm_m = 0.02;
  double h_arm_m = 0.01;
  // Motors and rotors: cylinders at the arm tip.
  double m_mot_kg = 0.02;
  double r_mot_m = 0.012;
  double h_mot_m = 0.02;
  double m_rot_kg = 0.005;
  double r_rot_m = 0.0635;
  double h_rot_m = 0.005;
  // Vertical offset of rotors 1 and 3 (+) vs 2 and 4 (-) so folded props do not collide (E.2).
  double rotor_z_offset_m = 0.01;
  std::array<double, 4> theta_rad{0.7853981633974483, 0.7853981633974483, 0.7853981633974483,
                                  0.7853981633974483};
  // Spin direction of each rotor seen from above: +1 = counter-clockwise (reaction torque -z).
  // Drag torque about body z of rotor i: tau_z,i = -spin_i * k_drag * f_i.
  std::array<double, 4> spin{1.0, -1.0, 1.0, -1.0};
  double k_drag_m = 0.016;     // drag torque / thrust, m
  double alpha_s = 0.03;       // motor time constant (E.5)
  double f_min_N = 0.0;        // per-rotor thrust limits
  double f_max_N = 4.0;
  double motor_tilt_rad = 0.0; // rotors tilted about their arm axis (gap_830g: 15°); 0 here
  Eigen::Vector3d drag_linear_Nspm = Eigen::Vector3d(0.1, 0.1, 0.2);  // body-frame linear drag
  double servo_rate_radps = 6.0;  // servo slew rate
  double servo_omega_n = 200.0;   // servo position-loop natural frequency, rad/s
  double theta_min_rad = 0.0;     // servo range of every arm (E.2: ~170°; [0, pi] reaches H and O)
  double theta_max_rad = 3.141592653589793;
  // Thrust lost to overlap (E.4.2), per unit of overlapped disk area (rotor_overlap.hpp): the
  // lower of two overlapping propellers, and a propeller over the central body.
  double overlap_loss_rotor = 0.0;
  double overlap_loss_body = 0.0;
  CameraDescription camera;       // the navigation camera
  // A second, forward camera for the foldable's gap detection (fold_gap in camera mode; the
  // Snapdragon board's forward camera, E.4.1) when `camera` looks down; unused elsewhere.
  CameraDescription forward_camera;
  EventCameraRig event_camera;    // App. D's event cameras (mono, stereo pair); unused elsewhere
  ImuNoise imu;                   // the IMU's noise (the simulator samples it; an estimator may use it)
  PoseSensorSpec pose_sensor;     // the VIO-like pose source: rate, latency, noise

  double total_mass_kg() const { return m_body_kg + 4.0 * (m_arm_kg + m_mot_kg + m_rot_kg); }
  // The largest mass-normalized collective thrust along z_B: four rotors at f_max, tilted rotors
  // losing cos(tilt). The controllers' thrust limits are shares of it (c_max_frac).
  double max_collective_accel_mps2() const { return 4.0 * f_max_N * std::cos(motor_tilt_rad) / total_mass_kg(); }

  // Values each in range but not a vehicle that can fly.
  template <class R> void valid(R& report) const {
    if (f_max_N <= f_min_N) report("f_max_N", "must exceed f_min_N");
    if (theta_max_rad <= theta_min_rad) report("theta_max_rad", "must exceed theta_min_rad");
    for (double t : theta_rad) {
      if (t < theta_min_rad - 1e-9 || t > theta_max_rad + 1e-9) {
        report("theta_rad", "arm angles must lie within [theta_min_rad, theta_max_rad]");
        break;
      }
    }
    if (4.0 * f_max_N <= total_mass_kg() * kGravity_mps2) {
      report("f_max_N", "four rotors cannot lift the vehicle's " + std::to_string(total_mass_kg()) + " kg");
    }
  }

  template <class V> void visit(V& v) {
    v.text("name", name, "vehicle name");
    v.num("m_body_kg", m_body_kg, 1e-3, 20.0, "central body mass, kg");
    v.num("l_body_m", l_body_m, 1e-3, 2.0, "central body length and width l, m (E.3.1)");
    v.num("h_body_m", h_body_m, 1e-3, 1.0, "central body height, m");
    v.num("r_body_m", r_body_m, -1.0, 1.0, "central body CoG offset from geometric centre, m");
    v.num("m_arm_kg", m_arm_kg, 0.0, 5.0, "mass of one arm, kg");
    v.num("l_pivot_m", l_pivot_m, 0.0, 1.0, "arm pivot offset l along x and y (E.12), m");
    v.num("b_arm_m", b_arm_m, 1e-3, 2.0, "arm length b, pivot to rotor axis (E.12), m");
    v.num("w_arm_m", w_arm_m, 1e-4, 0.5, "arm width, m");
    v.num("h_arm_m", h_arm_m, 1e-4, 0.5, "arm height, m");
    v.num("m_mot_kg", m_mot_kg, 0.0, 5.0, "motor mass, kg");
    v.num("r_mot_m", r_mot_m, 1e-4, 0.5, "motor radius, m");
    v.num("h_mot_m", h_mot_m, 1e-4, 0.5, "motor height, m");
    v.num("m_rot_kg", m_rot_kg, 0.0, 1.0, "rotor (propeller) mass, kg");
    v.num("r_rot_m", r_rot_m, 1e-3, 1.0, "rotor radius, m");
    v.num("h_rot_m", h_rot_m, 1e-4, 0.2, "rotor disk height, m");
    v.num("rotor_z_offset_m", rotor_z_offset_m, 0.0, 0.2,
          "rotors 1,3 sit +offset and 2,4 -offset along body z, m");
    v.num("theta_rad", theta_rad, -3.2, 3.2, "arm angles theta_1..4 (E.2), rad");
    v.num("spin", spin, -1.0, 1.0, "rotor spin directions, +1 counter-clockwise from above");
    v.num("k_drag_m", k_drag_m, 0.0, 1.0, "rotor drag torque to thrust ratio k, m");
    v.num("alpha_s", alpha_s, 1e-4, 1.0, "motor time constant alpha (E.5), s");
    v.num("f_min_N", f_min_N, 0.0, 100.0, "minimum thrust per rotor, N");
    v.num("f_max_N", f_max_N, 0.01, 200.0, "maximum thrust per rotor, N");
    v.num("motor_tilt_rad", motor_tilt_rad, -0.8, 0.8, "rotor tilt about the arm axis, rad");
    v.num("drag_linear_Nspm", drag_linear_Nspm, 0.0, 10.0, "linear drag per body axis, N s/m");
    v.num("servo_rate_radps", servo_rate_radps, 0.1, 100.0, "servo slew rate, rad/s");
    v.num("servo_omega_n", servo_omega_n, 1.0, 2000.0, "servo loop natural frequency, rad/s");
    v.num("theta_min_rad", theta_min_rad, -3.2, 3.2, "lower end of the arms' servo range, rad");
    v.num("theta_max_rad", theta_max_rad, -3.2, 3.2, "upper end of the arms' servo range, rad");
    v.num("overlap_loss_rotor", overlap_loss_rotor, 0.0, 2.0,
          "thrust loss of the lower propeller per overlapped fraction of its disk (E.4.2)");
    v.num("overlap_loss_body", overlap_loss_body, 0.0, 2.0,
          "thrust loss of a propeller per fraction of its disk over the central body (E.4.2)");
    v.section("camera", camera);
    v.section("forward_camera", forward_camera);
    v.section("event_camera", event_camera);
    v.section("imu", imu);
    v.section("pose_sensor", pose_sensor);
  }
};

}  // namespace swiftlet::msg
