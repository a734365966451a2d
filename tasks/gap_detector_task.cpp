// SPDX-License-Identifier: Apache-2.0
#include "tasks/gap_detector_task.hpp"

#include "core/clock.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::tasks {

namespace {
constexpr int64_t kMaxEstimateAge = 20 * kNsPerMs;  // as the tag detector's
}

GapDetectorTask::GapDetectorTask(perception::GapDetector& detector, const perception::GapPoseParams& params,
                                 const msg::CameraDescription& camera, const msg::GapDescription& gap, FramePool& frames,
                                 std::vector<Channel<msg::PoseMeasurement>*> out, double arena_mb,
                                 Sightings sightings)
    : detector_(detector), pose_(params, camera, gap), frames_(frames), out_(std::move(out)), camera_(camera),
      estimate_in_(sightings.estimate), sightings_out_(std::move(sightings.out)) {
  frames_.pool().filled().set_wakeup(&wakeup());  // real-time runtime: a frame wakes the task
  if (arena_mb > 0) arena_ = std::make_unique<heap::Arena>("gap_detector", heap::megabytes(arena_mb));
}

void GapDetectorTask::step(const Tick& tick) {
  if (estimate_in_ != nullptr) {
    msg::StateEstimate e;
    while (estimate_in_->pop(e)) history_.push(e);
  }
  msg::CameraFrame frame;
  if (!frames_.take_latest(tick.now_ns, frame)) return;
  ++stats_.frames;
  const int64_t t0 = monotonic_now_ns();
  // The first frame on the heap: the libraries allocate their lasting state (OpenCV's per-thread
  // buffers, libapriltag's profile) on first use, and that must not sit in the frame arena.
  const heap::ArenaScope frame_memory(stats_.frames > 1 ? arena_.get() : nullptr);
  const perception::GrayImageView view{frame.width, frame.height, frame.stride, frames_.pool().data(frame.slot)};
  const bool ok = detector_.detect(view, found_);
  frames_.pool().release(frame.slot);
  if (ok) {
    ++stats_.detections;
    if (found_.from_roi) ++stats_.from_roi;
    msg::PoseMeasurement z = pose_.body_pose(found_, frame.header);  // nowhere to go in fold_gap: no channel
    out_.publish(tick.now_ns, z);
    const msg::StateEstimate* x = estimate_in_ != nullptr ? history_.at(frame.header.stamp_ns, kMaxEstimateAge) : nullptr;
    if (x != nullptr) {
      // T_WG = T_WB T_BC T_CG at the capture time.
      Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
      T_WB.linear() = x->q_WB.toRotationMatrix();
      T_WB.translation() = x->p_WB;
      Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
      T_BC.linear() = camera_.R_BC();
      T_BC.translation() = camera_.p_BC_m;
      const Eigen::Isometry3d T_WG = T_WB * T_BC * found_.T_CG;
      msg::GapSighting s;
      s.header = frame.header;
      s.center_W = T_WG.translation();
      s.q_WG = Eigen::Quaterniond(T_WG.linear()).normalized();
      s.width_m = found_.width_m;
      s.height_m = found_.height_m;
      s.distance_m = found_.T_CG.translation().norm();
      s.reprojection_px = found_.reproj_err_px;
      sightings_out_.publish(tick.now_ns, s);
    }
  }
  stats_.detect_ns.record(monotonic_now_ns() - t0);
}

}  // namespace swiftlet::tasks
