// SPDX-License-Identifier: Apache-2.0
// VIO-like pose sensor: captures the true pose at rate_hz, adds position noise and a small
// body-frame rotation-vector attitude noise, and releases each capture latency_s after it was
// taken, stamped with the capture time (the EKF handles the delay); those four are the vehicle's
// (msg::PoseSensorSpec). Fixed-capacity ring: nothing is allocated after construction; when full
// the oldest capture is dropped.
//
// With landmarks (set_world: the PAMPC missions' points of interest and light spots, B.5.2) the
// VIO needs one of them in the camera image to track. While none is in view it is degraded:
// its noise grows by degraded_noise_gain and a position drift accumulates (a random walk of the
// drift velocity, so the drift is smooth like integrated IMU error). With a landmark back in view
// the drift velocity decays over recovery_tau_s (the VIO re-converging its velocity: a step would
// be an acceleration the IMU never felt, which the EKF's gate then rejects for good), and the
// accumulated drift stays (VIO has no loop closure). The reported sigma_p_m carries the drift's
// expected spread, as a VIO's covariance would, so the EKF follows the drifting VIO rather than
// gating it. After lost_after_s without any landmark the track is lost for good: no more poses
// (the EKF dead-reckons on the IMU). Without landmarks the sensor behaves, and draws noise, as
// before. These are the world's (VioDegradationParams, the mission's `vio:`).
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "core/msg/camera.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/msg/pose_sensor_spec.hpp"
#include "sim/landmark_visibility.hpp"
#include "sim/plant_state.hpp"

namespace swiftlet::sim {

// How the VIO degrades in the world (the mission's `vio:` section; only when the simulator gives
// the sensor landmarks). The sensor's own rate, latency and noise are the vehicle's
// (msg::PoseSensorSpec, config/vehicles/*.yaml `pose_sensor:`).
struct VioDegradationParams {
  double landmark_min_depth_m = 0.3;     // nearer than this along the optical axis: not trackable
  double degraded_noise_gain = 4.0;      // noise (and reported sigma) factor while degraded
  double drift_rw_mps_per_sqrt_s = 0.3;  // drift velocity random walk while degraded
  double recovery_tau_s = 0.5;           // drift velocity decay once a landmark is back in view
  double lost_after_s = 1.5;             // degraded this long: track lost, no more poses
  // The take-off pad is textured: the simulator adds a landmark on the floor this far ahead of
  // the start pose (takeoff_pad_W), so the VIO initializes and climbs on it. 0: no pad.
  double takeoff_pad_ahead_m = 0.45;

  template <class V> void visit(V& v) {
    v.num("landmark_min_depth_m", landmark_min_depth_m, 0.0, 100.0,
          "landmarks nearer than this along the optical axis are not tracked, m");
    v.num("degraded_noise_gain", degraded_noise_gain, 1.0, 1000.0, "noise factor while no landmark is in view");
    v.num("drift_rw_mps_per_sqrt_s", drift_rw_mps_per_sqrt_s, 0.0, 100.0,
          "drift velocity random walk while no landmark is in view, m/s/sqrt(s)");
    v.num("recovery_tau_s", recovery_tau_s, 1e-3, 100.0,
          "time constant of the drift velocity's decay once a landmark is back in view, s");
    v.num("lost_after_s", lost_after_s, 0.0, 3600.0, "time without landmarks after which the track is lost, s");
    v.num("takeoff_pad_ahead_m", takeoff_pad_ahead_m, 0.0, 10.0,
          "textured take-off pad on the floor this far ahead of the start (a landmark), m; 0: none");
  }
};

class PoseSensor {
 public:
  struct VioStats {
    uint64_t captures = 0;
    uint64_t degraded_captures = 0;  // captured with no landmark in view
    uint64_t dropped_captures = 0;   // not delivered: track lost
    bool track_lost = false;
    int64_t lost_at_ns = -1;
    double degraded_s = 0.0;         // time spent degraded, at capture resolution
    double max_drift_m = 0.0;
    Eigen::Vector3d drift_W = Eigen::Vector3d::Zero();  // accumulated, persists
  };

  PoseSensor(const msg::PoseSensorSpec& spec, const VioDegradationParams& degradation, uint64_t seed);
  // Landmarks the VIO tracks, seen by `camera` from the true pose. Call before the first observe.
  void set_world(const LandmarkWorld& world, const msg::CameraDescription& camera);
  void observe(const PlantState& s);  // captures when a capture time has been reached
  // Pops the oldest capture with capture time + latency <= now_ns; false when none is due.
  bool pop_ready(int64_t now_ns, msg::PoseMeasurement& out);
  const VioStats& vio_stats() const { return vio_; }

 private:
  bool track(const PlantState& s);  // VIO state at a capture; false: track lost, no output

  msg::PoseSensorSpec spec_;
  VioDegradationParams degradation_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int64_t latency_ns_;
  int64_t t_first_ns_ = 0;
  int64_t n_captures_ = 0;
  bool started_ = false;
  uint64_t seq_ = 0;
  std::vector<msg::PoseMeasurement> ring_;
  size_t head_ = 0;  // oldest
  size_t size_ = 0;
  // VIO degradation.
  bool landmarks_ = false;
  LandmarkWorld world_;
  msg::CameraDescription camera_;
  bool degraded_ = false;
  int64_t last_capture_ns_ = 0;
  int64_t last_seen_ns_ = 0;
  Eigen::Vector3d drift_v_W_ = Eigen::Vector3d::Zero();
  double degraded_for_s_ = 0.0;  // this episode
  double drift_sigma_m_ = 0.0;   // drift spread the VIO reports on top of its noise
  VioStats vio_;
};

}  // namespace swiftlet::sim
