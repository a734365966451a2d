// SPDX-License-Identifier: Apache-2.0
// VIO-like pose sensor: captures the true pose at rate_hz, adds position noise and a small
// body-frame rotation-vector attitude noise, and releases each capture latency_s after it was
// taken, stamped with the capture time (the EKF handles the delay). Fixed-capacity ring: nothing
// is allocated after construction; when full the oldest capture is dropped.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "core/msg/pose_measurement.hpp"
#include "sim/plant_state.hpp"

namespace swiftlet::sim {

struct PoseSensorParams {
  double rate_hz = 30.0;
  double latency_s = 0.020;
  double sigma_p_m = 0.005;
  double sigma_q_rad = 0.005;

  template <class V> void visit(V& v) {
    v.num("rate_hz", rate_hz, 0.1, 1000.0, "capture rate, Hz");
    v.num("latency_s", latency_s, 0.0, 1.0, "delay from capture to delivery, s");
    v.num("sigma_p_m", sigma_p_m, 0.0, 10.0, "position noise 1-sigma per axis, m");
    v.num("sigma_q_rad", sigma_q_rad, 0.0, 1.0, "attitude noise 1-sigma per axis, rad");
  }
};

class PoseSensor {
 public:
  PoseSensor(const PoseSensorParams& params, uint64_t seed);
  void observe(const PlantState& s);  // captures when a capture time has been reached
  // Pops the oldest capture with capture time + latency <= now_ns; false when none is due.
  bool pop_ready(int64_t now_ns, msg::PoseMeasurement& out);

 private:
  PoseSensorParams params_;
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
};

}  // namespace swiftlet::sim
