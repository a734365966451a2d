// SPDX-License-Identifier: Apache-2.0
// Downward time-of-flight rangefinder (TeraRanger-like, F.2.6 take-off and touch-down): casts a
// ray along -z_B from its mount and returns the distance to the landing pad's top (a square of
// pad_size at the platform pose, F.3.4) or else to the ground, minus mount_height_m so that 0
// means the landing gear touches. Gaussian noise; out of [min_range_m, max_range_m] → invalid.
#pragma once
#include <cstdint>
#include <random>

#include <Eigen/Geometry>

#include "core/msg/range_sample.hpp"
#include "sim/platform_path.hpp"

namespace swiftlet::sim {

struct RangefinderParams {
  double rate_hz = 50.0;
  double sigma_m = 0.01;
  double min_range_m = 0.0;
  double max_range_m = 14.0;       // TeraRanger One
  Eigen::Vector3d p_BR_m = Eigen::Vector3d(0.0, 0.0, -0.05);
  double mount_height_m = 0.08;    // sensor above the landing gear's bottom

  template <class V> void visit(V& v) {
    v.num("rate_hz", rate_hz, 1.0, 1000.0, "sample rate, Hz");
    v.num("sigma_m", sigma_m, 0.0, 1.0, "range noise 1-sigma, m");
    v.num("min_range_m", min_range_m, 0.0, 10.0, "shortest valid reading, m");
    v.num("max_range_m", max_range_m, 0.1, 100.0, "longest valid reading, m");
    v.num("p_BR_m", p_BR_m, -1.0, 1.0, "sensor position in B, m");
    v.num("mount_height_m", mount_height_m, 0.0, 1.0, "sensor height above the landing gear's bottom, m");
  }
};

// Distance along -z_B from o to the pad top or the ground (z = ground_z); < 0 if pointing up.
double ray_to_pad_or_ground(const Eigen::Vector3d& o_W, const Eigen::Vector3d& down_W, const PlatformState* pad,
                            double pad_size_m, double ground_z_m);

class Rangefinder {
 public:
  Rangefinder(const RangefinderParams& params, uint64_t seed) : params_(params), rng_(seed) {}
  // A sample when one is due at t_ns (rate_hz), else false. pad may be nullptr (no platform).
  bool sample(int64_t t_ns, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB, const PlatformState* pad,
              double pad_size_m, msg::RangeSample& out);

 private:
  RangefinderParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int64_t next_ns_ = 0;
  uint64_t seq_ = 0;
};

}  // namespace swiftlet::sim
