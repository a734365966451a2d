// SPDX-License-Identifier: Apache-2.0
// Injected faults (DESIGN §4 `fault.*`, issue 12), each a window of sim time — `at_s` after the
// start, for `for_s` (0: never) — applied by the plant task between the simulated sensors and
// actuators and the flight graph's drivers, so the flight graph meets them as it would meet a bad
// sensor or a bad motor:
//   imu_dropout     no IMU sample leaves the sensor;
//   imu_spike       single-sample outliers of acc_mps2 / gyro_radps in a random direction, at
//                   rate_hz (Poisson) — vibration or a bus glitch;
//   imu_bias_jump   the biases step by acc_mps2 / gyro_radps (along body x / z) — a thermal or
//                   shock shift the EKF must re-estimate;
//   pose_dropout    no VIO pose leaves the sensor (tracking lost);
//   pose_jump       VIO positions shifted by (dx_m, dy_m, dz_m) — a relocalization jump;
//   motor_weak      motor `motor` delivers `scale` of its command (a damaged propeller);
//   motor_saturation every motor limited to max_frac of the vehicle's f_max (a sagging battery);
//   mpc_slow        the MPC burns extra_ms of CPU time per step (missions with the PAMPC): its
//                   overruns make a deadline storm, and the failsafe hovers and lands;
//   mpc_nan         the MPC's command is not finite: the MPC task flies the position controller;
//   servo_stuck     the foldable's arm `arm` stays at the angle it had when the fault began (a
//                   jammed or unpowered servo), whatever it is commanded;
//   clock_jitter    (--realtime only) every periodic task's release late by up to max_us more;
//   missed_releases (--realtime only) task `task` misses every release (starved, as by a
//                   higher-priority process);
//   recorder_stall  every recorder step takes ms longer (a slow disk): its queues drop, counted;
//   camera_drop     each camera frame is lost with probability frac (a flaky link or driver);
//   camera_blackout no camera frame at all (a lens covered, a camera reset);
//   event_storm     the event cameras fire factor times their events, the extra ones uniform noise
//                   over the sensor (flicker, a sudden light change): the detector must shed load;
//   detection_gap_s landing only: the down camera goes dark detection_gap_after_s after the pad
//                   first came into its view (issue 05).
// Deterministic for a seed (its own random stream); counts what it did.
#pragma once
#include <array>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

#include "core/msg/commands.hpp"
#include "core/msg/event.hpp"
#include "core/msg/imu_sample.hpp"
#include "core/msg/pose_measurement.hpp"
#include "tasks/compute_faults.hpp"

namespace swiftlet::sim {

struct FaultWindow {
  double at_s = 0.0;
  double for_s = 0.0;  // 0: the fault never happens
  bool active(int64_t t_ns) const;
  template <class V> void visit(V& v) {
    v.num("at_s", at_s, 0.0, 3600.0, "start, s of sim time");
    v.num("for_s", for_s, 0.0, 3600.0, "duration, s (0: none)");
  }
};

struct ImuSpikeFault : FaultWindow {
  double rate_hz = 20.0;
  double acc_mps2 = 60.0;
  double gyro_radps = 10.0;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("rate_hz", rate_hz, 0.0, 1000.0, "spikes per second (Poisson), Hz");
    v.num("acc_mps2", acc_mps2, 0.0, 1000.0, "accelerometer spike magnitude, m/s²");
    v.num("gyro_radps", gyro_radps, 0.0, 100.0, "gyro spike magnitude, rad/s");
  }
};

struct ImuBiasJumpFault : FaultWindow {
  double acc_mps2 = 0.5;
  double gyro_radps = 0.05;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("acc_mps2", acc_mps2, -100.0, 100.0, "accelerometer bias step along body x, m/s²");
    v.num("gyro_radps", gyro_radps, -10.0, 10.0, "gyro bias step about body z, rad/s");
  }
};

struct PoseJumpFault : FaultWindow {
  Eigen::Vector3d d_m = Eigen::Vector3d(1.0, 0.0, 0.0);
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("d_m", d_m, -1000.0, 1000.0, "offset added to the VIO positions, m");
  }
};

struct MotorWeakFault : FaultWindow {
  int motor = 0;
  double scale = 0.7;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("motor", motor, 0, 3, "the weak motor, 0..3");
    v.num("scale", scale, 0.0, 1.0, "share of its command it delivers");
  }
};

struct MotorSaturationFault : FaultWindow {
  double max_frac = 0.6;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("max_frac", max_frac, 0.0, 1.0, "each motor's thrust limit as a share of f_max");
  }
};

struct MpcSlowFault : FaultWindow {
  double extra_ms = 15.0;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("extra_ms", extra_ms, 0.0, 1000.0, "CPU time the MPC burns per step, ms");
  }
};

struct ServoStuckFault : FaultWindow {
  int arm = 0;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("arm", arm, 0, 3, "the stuck arm, 0..3");
  }
};

struct ClockJitterFault : FaultWindow {
  double max_us = 500.0;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("max_us", max_us, 0.0, 1e6, "largest extra release delay, µs (uniform; --realtime)");
  }
};

struct MissedReleasesFault : FaultWindow {
  std::string task = "controller";
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.text("task", task, "the periodic task whose releases are missed (--realtime)");
  }
};

struct RecorderStallFault : FaultWindow {
  double ms = 200.0;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("ms", ms, 0.0, 10000.0, "extra time each recorder step (a 20 ms period) takes, ms");
  }
};

struct CameraDropFault : FaultWindow {
  double frac = 0.5;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("frac", frac, 0.0, 1.0, "share of the frames lost (each independently)");
  }
};

struct EventStormFault : FaultWindow {
  int factor = 10;
  template <class V> void visit(V& v) {
    FaultWindow::visit(v);
    v.num("factor", factor, 1, 1000, "events fired per event the scene makes (the rest uniform noise)");
  }
};

struct FaultParams {
  FaultWindow imu_dropout;
  ImuSpikeFault imu_spike;
  ImuBiasJumpFault imu_bias_jump;
  FaultWindow pose_dropout;
  PoseJumpFault pose_jump;
  MotorWeakFault motor_weak;
  MotorSaturationFault motor_saturation;
  MpcSlowFault mpc_slow;
  FaultWindow mpc_nan;
  ServoStuckFault servo_stuck;
  ClockJitterFault clock_jitter;
  MissedReleasesFault missed_releases;
  RecorderStallFault recorder_stall;
  CameraDropFault camera_drop;
  FaultWindow camera_blackout;
  EventStormFault event_storm;
  // Landing's down camera (worlds that read "fault"): a blackout during tracking; 0 = none.
  double detection_gap_s = 0.0;
  double detection_gap_after_s = 3.0;
  bool detection_gap_keys = false;  // set by SimConfig: the world has the down camera

  template <class V> void visit(V& v) {
    v.section("imu_dropout", imu_dropout);
    v.section("imu_spike", imu_spike);
    v.section("imu_bias_jump", imu_bias_jump);
    v.section("pose_dropout", pose_dropout);
    v.section("pose_jump", pose_jump);
    v.section("motor_weak", motor_weak);
    v.section("motor_saturation", motor_saturation);
    v.section("mpc_slow", mpc_slow);
    v.section("mpc_nan", mpc_nan);
    v.section("servo_stuck", servo_stuck);
    v.section("clock_jitter", clock_jitter);
    v.section("missed_releases", missed_releases);
    v.section("recorder_stall", recorder_stall);
    v.section("camera_drop", camera_drop);
    v.section("camera_blackout", camera_blackout);
    v.section("event_storm", event_storm);
    if (detection_gap_keys) {
      v.num("detection_gap_s", detection_gap_s, 0.0, 3600.0, "down-camera blackout duration, s (0: none)");
      v.num("detection_gap_after_s", detection_gap_after_s, 0.0, 3600.0,
            "blackout start after the pad first comes into the camera's view, s");
    }
  }
};

// The camera faults of one camera task (frames or events): its own random stream and counters,
// because the world's sensor tasks run on their own threads in the real-time runtime.
class CameraFaults {
 public:
  CameraFaults(const FaultParams& p, uint64_t seed) : p_(p), rng_(seed) {}
  // false: the frame is lost (camera_drop, camera_blackout).
  bool keep_frame(int64_t t_ns);
  // Events fired per event of the scene at t (event_storm; 1 outside the storm).
  int storm_factor(int64_t t_ns) const { return p_.event_storm.active(t_ns) ? p_.event_storm.factor : 1; }
  // One storm event at t: a uniform pixel of a width x height sensor, either polarity.
  msg::Event storm_event(int64_t t_ns, int width, int height);

  struct Counters {
    uint64_t frames_dropped = 0;
    uint64_t frames_blacked_out = 0;
    uint64_t storm_events = 0;
  };
  const Counters& counters() const { return counters_; }

 private:
  const FaultParams& p_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Counters counters_;
};

class FaultInjector {
 public:
  FaultInjector(const FaultParams& p, double f_max_N, uint64_t seed);
  // false: the sample is lost.
  bool imu(msg::ImuSample& s, int64_t t_ns);
  bool pose(msg::PoseMeasurement& z, int64_t t_ns);
  void motors(msg::MotorCommand& c, int64_t t_ns);
  // The arm command the servos get: the stuck arm held where it was (theta_rad: the arms now).
  void arms(msg::ArmCommand& c, const std::array<double, 4>& theta_rad, int64_t t_ns);

  struct Counters {
    uint64_t imu_dropped = 0;
    uint64_t imu_spikes = 0;
    uint64_t imu_biased = 0;
    uint64_t poses_dropped = 0;
    uint64_t poses_jumped = 0;
    uint64_t motor_weak_ticks = 0;
    uint64_t motor_saturated_ticks = 0;
    uint64_t servo_stuck_ticks = 0;
  };
  const Counters& counters() const { return counters_; }
  bool any_configured() const;
  // A camera task's faults (wiring time: one per camera, each with its own random stream).
  CameraFaults& camera();
  // The faults the flight graph injects into its own computation (FlightGraph::Bindings).
  const tasks::ComputeFaults& compute_faults() const { return compute_; }
  nlohmann::json summary() const;  // summary.json `faults`

 private:
  Eigen::Vector3d unit_vector();

  FaultParams p_;
  tasks::ComputeFaults compute_;
  double f_max_N_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int64_t last_imu_ns_ = -1;
  double stuck_theta_rad_ = 0.0;
  bool stuck_latched_ = false;
  Counters counters_;
  uint64_t seed_;
  std::vector<std::unique_ptr<CameraFaults>> cameras_;
};

}  // namespace swiftlet::sim
