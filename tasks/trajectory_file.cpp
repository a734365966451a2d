// SPDX-License-Identifier: Apache-2.0
#include "tasks/trajectory_file.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace swiftlet::tasks {

bool load_tum_trajectory(const std::string& path, mission::SampledTrajectory& out, std::string& error) {
  out = {};
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    double v[8];
    for (double& x : v) {
      if (!(ls >> x) || !std::isfinite(x)) {
        error = path + ":" + std::to_string(line_no) + ": expected 8 finite numbers (t x y z qx qy qz qw)";
        return false;
      }
    }
    const double qn = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(qn - 1.0) > 1e-3) {
      error = path + ":" + std::to_string(line_no) + ": quaternion is not unit (norm " + std::to_string(qn) + ")";
      return false;
    }
    if (!out.t_s.empty() && !(v[0] > out.t_s.back())) {
      error = path + ":" + std::to_string(line_no) + ": time does not increase";
      return false;
    }
    const double qx = v[4] / qn, qy = v[5] / qn, qz = v[6] / qn, qw = v[7] / qn;
    double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    if (!out.yaw_rad.empty()) yaw = out.yaw_rad.back() + std::remainder(yaw - out.yaw_rad.back(), 2.0 * std::numbers::pi);
    out.t_s.push_back(v[0]);
    out.p_W.emplace_back(v[1], v[2], v[3]);
    out.yaw_rad.push_back(yaw);
  }
  if (out.empty()) {
    error = path + ": fewer than 2 trajectory samples";
    return false;
  }
  return true;
}

}  // namespace swiftlet::tasks
