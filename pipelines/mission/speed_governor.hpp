// SPDX-License-Identifier: Apache-2.0
// The latency-aware speed governor (DESIGN §1, ours, beyond the thesis): caps the commanded speed
// at the largest speed the perception-latency model allows, v̄ = s / (τ + 2√(r/ū)) (C.9), with
// τ the measured perception latency — a quantile (p99) of the obstacle pipeline's latency over a
// sliding window — plus the sensor's own latency, and a margin: cap = (1 − margin) v̄.
//
// Samples come from the runtime's clock (a detection's arrival at the avoidance minus the time
// of the newest event it holds), so the lockstep runtime measures the modelled pipeline
// deterministically and the real-time runtime the real one. Fixed memory: the window keeps the
// newest kMaxSamples samples, and the quantile is taken over those inside window_s. Before the
// first sample in the window the cap is the last one computed (none: unlimited).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace swiftlet::mission {

struct SpeedGovernorParams {
  bool enabled = false;
  double window_s = 0.5;          // sliding window of latency samples
  double quantile = 0.99;
  double sensor_latency_s = 1e-3;  // added to the measured quantile (the event camera: a driver packet)
  double range_m = 0.0;           // s: where an obstacle is first seen (0: the mission kit's, C.10 / C.11.1)
  double accel_mps2 = 0.0;        // ū: the lateral acceleration the avoidance can command (0: the kit's)
  double radius_m = 0.35;         // r = r_v + r_o: dodge_860g's 0.25 m plus a 0.1 m ball
  double margin = 0.2;            // cap = (1 - margin) v̄

  template <class V> void visit(V& v) {
    v.flag("enabled", enabled, "cap the commanded speed at the latency model's safe speed (C.9)");
    v.num("window_s", window_s, 0.01, 60.0, "sliding window of the measured perception latency, s");
    v.num("quantile", quantile, 0.5, 1.0, "quantile of the window's latency samples taken as tau");
    v.num("sensor_latency_s", sensor_latency_s, 0.0, 1.0, "sensor latency added to the measured quantile, s");
    v.num("range_m", range_m, 0.0, 1000.0, "sensing range s, m (0: the kit's, from the camera and the obstacle size)");
    v.num("accel_mps2", accel_mps2, 0.0, 1000.0,
          "lateral acceleration limit u, m/s^2 (0: the kit's, from the avoidance's tilt limit)");
    v.num("radius_m", radius_m, 0.01, 100.0, "vehicle plus obstacle radius r to clear, m");
    v.num("margin", margin, 0.0, 0.9, "cap = (1 - margin) * v_bar");
  }
};

class SpeedGovernor {
 public:
  static constexpr size_t kMaxSamples = 2048;
  struct State {
    uint64_t samples = 0;        // in the window at the last update
    double latency_q_s = 0.0;    // the window's quantile
    double tau_s = 0.0;          // plus the sensor latency
    double v_bar_mps = std::numeric_limits<double>::infinity();  // C.9
    double cap_mps = std::numeric_limits<double>::infinity();    // (1 - margin) v_bar
  };

  explicit SpeedGovernor(const SpeedGovernorParams& params) : params_(params) {}
  const SpeedGovernorParams& params() const { return params_; }

  // One latency sample, measured at t_ns (non-decreasing).
  void add(int64_t t_ns, int64_t latency_ns);
  // The window ending at now_ns: its quantile, the model's speed and the cap.
  const State& update(int64_t now_ns);
  const State& state() const { return state_; }
  // The commanded speed after the cap (disabled: unchanged).
  double limit(double speed_mps) const;

 private:
  struct Sample {
    int64_t t_ns, latency_ns;
  };
  SpeedGovernorParams params_;
  std::array<Sample, kMaxSamples> ring_{};
  std::array<int64_t, kMaxSamples> scratch_{};
  size_t head_ = 0, size_ = 0;  // oldest at head_
  State state_;
};

}  // namespace swiftlet::mission
