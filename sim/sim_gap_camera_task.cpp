// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_gap_camera_task.hpp"

#include <cmath>

#include "sim/camera_frames.hpp"

namespace swiftlet::sim {

void SimGapCameraTask::step(const Tick& tick) {
  if (truth_in_.pop_latest(truth_)) have_truth_ = true;
  if (!have_truth_) return;
  if (t_first_ns_ < 0) t_first_ns_ = tick.now_ns;
  const int64_t next_ns = t_first_ns_ + std::llround(static_cast<double>(captures_) * 1e9 / rate_hz_);
  if (tick.now_ns < next_ns) return;
  const uint64_t k = captures_++;
  if (faults_ != nullptr && !faults_->keep_frame(tick.now_ns)) return;
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.translate(truth_.p_WB);
  T_WB.rotate(truth_.q_WB);
  if (render_into(frames_, camera_, scene_, CameraRenderer::T_WC(T_WB, camera_.camera()), k, tick.now_ns, k)) {
    ++rendered_;
  }
}

}  // namespace swiftlet::sim
