// SPDX-License-Identifier: Apache-2.0
#include "tasks/gap_detector_task.hpp"

#include "core/clock.hpp"

namespace swiftlet::tasks {

GapDetectorTask::GapDetectorTask(perception::GapDetector& detector, const GapPoseParams& params,
                                 const msg::CameraDescription& camera, const msg::GapDescription& gap, FramePool& frames,
                                 std::vector<Channel<msg::PoseMeasurement>*> out)
    : detector_(detector), params_(params), T_CB_(camera.T_BC().inverse()), frames_(frames), out_(std::move(out)) {
  T_WG_.linear() = gap.R_WG();
  T_WG_.translation() = gap.center_W;
  frames_.filled().set_wakeup(&wakeup());  // real-time runtime: a frame wakes the task
}

void GapDetectorTask::step(const Tick& tick) {
  msg::CameraFrame frame;
  if (!frames_.take_latest(frame)) return;
  ++stats_.frames;
  const int64_t t0 = monotonic_now_ns();
  const perception::GrayImageView view{frame.width, frame.height, frame.stride, frames_.data(frame.slot)};
  const bool ok = detector_.detect(view, found_);
  frames_.release(frame.slot);
  if (ok) {
    const Eigen::Isometry3d T_WB = T_WG_ * found_.T_CG.inverse() * T_CB_;
    msg::PoseMeasurement z;
    z.header = frame.header;
    z.header.seq = seq_++;
    z.p_WB = T_WB.translation();
    z.q_WB = Eigen::Quaterniond(T_WB.linear()).normalized();
    z.sigma_p_m = params_.sigma_p_min_m + params_.sigma_p_per_m * found_.T_CG.translation().norm();
    z.sigma_q_rad = params_.sigma_q_rad;
    z.has_attitude = true;
    for (auto* ch : out_) ch->push(z);
    if (rec_ != nullptr) rec_->push(tick.now_ns, z);
    ++stats_.detections;
    if (found_.from_roi) ++stats_.from_roi;
  }
  stats_.detect_ns.record(monotonic_now_ns() - t0);
}

}  // namespace swiftlet::tasks
