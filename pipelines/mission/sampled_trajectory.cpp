// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/sampled_trajectory.hpp"

#include <algorithm>

namespace swiftlet::mission {

void SampledTrajectory::locate(double t, size_t& i, double& w) const {
  if (t <= t_s.front()) {
    i = 0;
    w = 0.0;
    return;
  }
  if (t >= t_s.back()) {
    i = t_s.size() - 2;
    w = 1.0;
    return;
  }
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  i = static_cast<size_t>(it - t_s.begin()) - 1;
  w = (t - t_s[i]) / (t_s[i + 1] - t_s[i]);
}

Eigen::Vector3d SampledTrajectory::position(double t) const {
  size_t i = 0;
  double w = 0.0;
  locate(t, i, w);
  return (1.0 - w) * p_W[i] + w * p_W[i + 1];
}

double SampledTrajectory::yaw(double t) const {
  size_t i = 0;
  double w = 0.0;
  locate(t, i, w);
  return (1.0 - w) * yaw_rad[i] + w * yaw_rad[i + 1];
}

}  // namespace swiftlet::mission
