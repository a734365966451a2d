// SPDX-License-Identifier: Apache-2.0
// Small builders the mission state machines share: the yaw of an attitude, a hold-position
// segment, a rest-to-rest min-jerk segment (DESIGN §8) with yaw taking the short way round.
#pragma once
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/msg/reference.hpp"
#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::mission {

inline double yaw_of(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// `to` shifted by whole turns to lie within π of `from`, so interpolation takes the short way.
inline double unwrap_near(double from, double to) { return from + std::remainder(to - from, 2.0 * std::numbers::pi); }

inline msg::ReferenceSegment hold_segment(const Eigen::Vector3d& p, double yaw, int64_t t_ns, bool armed) {
  msg::ReferenceSegment seg;
  seg.header.stamp_ns = t_ns;
  seg.t0_ns = t_ns;
  seg.coeffs.col(0) = p;
  seg.yaw0_rad = seg.yaw1_rad = yaw;
  seg.armed = armed;
  return seg;
}

inline msg::ReferenceSegment min_jerk_segment(const planning::AxisState3& from, const planning::AxisState3& to,
                                              double T, double yaw0, double yaw1, int64_t t_ns) {
  return planning::to_segment(planning::MinJerkPrimitive(from, to, T), t_ns, yaw0, unwrap_near(yaw0, yaw1), true);
}

inline msg::ReferenceSegment min_jerk_segment(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double T,
                                              double yaw, int64_t t_ns) {
  planning::AxisState3 a, b;
  a.p = from;
  b.p = to;
  return min_jerk_segment(a, b, T, yaw, yaw, t_ns);
}

}  // namespace swiftlet::mission
