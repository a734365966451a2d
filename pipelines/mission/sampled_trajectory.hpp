// SPDX-License-Identifier: Apache-2.0
// A recorded trajectory as time-stamped positions and headings (e.g. the UZH-FPV ground truth,
// loaded by tasks/trajectory_file), read back by linear interpolation, clamped at both ends.
// Filled once at start-up; lookups are a binary search: no allocation in the mission step.
#pragma once
#include <vector>

#include <Eigen/Core>

namespace swiftlet::mission {

struct SampledTrajectory {
  std::vector<double> t_s;            // strictly increasing
  std::vector<Eigen::Vector3d> p_W;
  std::vector<double> yaw_rad;        // unwrapped: continuous across ±π

  bool empty() const { return t_s.size() < 2; }
  double t_begin() const { return t_s.front(); }
  double t_end() const { return t_s.back(); }
  Eigen::Vector3d position(double t) const;
  double yaw(double t) const;

 private:
  // Index i and weight w with t between t_s[i] and t_s[i+1].
  void locate(double t, size_t& i, double& w) const;
};

}  // namespace swiftlet::mission
