// SPDX-License-Identifier: Apache-2.0
// Landing from a hover, as the missions that land share it: min-jerk down to just above the
// ground, then a slow constant-speed descent until the estimate has been low and nearly still for
// touchdown_hold_s (ground contact), then motors off. Pure; the mission state machine calls
// begin() on entering Land and step() every mission step.
#pragma once
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

struct LandDescentParams {
  double land_time_s = 3.0;            // min-jerk descent to land_approach_height_m
  double land_approach_height_m = 0.15;
  double touchdown_speed_mps = 0.25;   // final constant-speed descent
  double touchdown_height_m = 0.05;    // estimate within this of the ground height …
  double touchdown_hold_s = 0.3;       // … and nearly still for this long → landed
};

class LandDescent {
 public:
  explicit LandDescent(const LandDescentParams& p = {}) : p_(p) {}
  // From hovering at from_W down to ground_z (the start's height); returns the first segment.
  msg::ReferenceSegment begin(const Eigen::Vector3d& from_W, double ground_z, double yaw, int64_t t_ns) {
    low_W_ = Eigen::Vector3d(from_W.x(), from_W.y(), ground_z + p_.land_approach_height_m);
    ground_z_ = ground_z;
    yaw_ = yaw;
    descent_t0_ns_ = t_ns + s_to_ns(p_.land_time_s);
    descending_ = false;
    touchdown_since_ns_ = -1;
    return min_jerk_segment(from_W, low_W_, p_.land_time_s, yaw, t_ns);
  }
  // Updates ref (the slow descent once the min-jerk part is over, motors off when landed);
  // true once landed.
  bool step(const msg::StateEstimate& x, int64_t t_ns, msg::ReferenceSegment& ref) {
    if (t_ns >= descent_t0_ns_ && !descending_) {
      descending_ = true;
      // Constant-speed descent, long enough to reach well below the ground: contact ends it.
      ref = hold_segment(low_W_, yaw_, t_ns, true);
      ref.duration_s = 60.0;
      ref.coeffs.col(1) = Eigen::Vector3d(0, 0, -p_.touchdown_speed_mps);
    }
    const bool low = x.p_WB.z() - ground_z_ < p_.touchdown_height_m;
    const bool still = std::abs(x.v_WB.z()) < 0.5 * p_.touchdown_speed_mps;
    if (t_ns >= descent_t0_ns_ && low && still) {
      if (touchdown_since_ns_ < 0) touchdown_since_ns_ = t_ns;
      if (ns_to_s(t_ns - touchdown_since_ns_) >= p_.touchdown_hold_s) {
        ref = hold_segment(x.p_WB, yaw_, t_ns, false);
        return true;
      }
    } else {
      touchdown_since_ns_ = -1;
    }
    return false;
  }

 private:
  LandDescentParams p_;
  Eigen::Vector3d low_W_ = Eigen::Vector3d::Zero();
  double ground_z_ = 0.0, yaw_ = 0.0;
  int64_t descent_t0_ns_ = 0, touchdown_since_ns_ = -1;
  bool descending_ = false;
};

}  // namespace swiftlet::mission
