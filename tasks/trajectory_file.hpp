// SPDX-License-Identifier: Apache-2.0
// Reads a TUM-format trajectory file (`t x y z qx qy qz qw` per line, `#` comments; extra
// columns ignored) into a SampledTrajectory for the `track` mission. Strict: a malformed line,
// non-finite value, non-unit quaternion or non-increasing time is an error naming the line.
#pragma once
#include <string>

#include "pipelines/mission/sampled_trajectory.hpp"

namespace swiftlet::tasks {

bool load_tum_trajectory(const std::string& path, mission::SampledTrajectory& out, std::string& error);

}  // namespace swiftlet::tasks
