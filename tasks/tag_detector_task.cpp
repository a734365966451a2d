// SPDX-License-Identifier: Apache-2.0
#include "tasks/tag_detector_task.hpp"

#include "core/clock.hpp"

namespace swiftlet::tasks {

TagDetectorTask::TagDetectorTask(perception::TagDetector& detector, const perception::TagPoseParams& pose,
                                 const msg::CameraDescription& camera, FramePool& frames,
                                 Channel<msg::StateEstimate>& estimate, std::vector<Channel<msg::TargetDetection>*> out,
                                 double arena_mb)
    : detector_(detector), pose_(pose), camera_(camera), frames_(frames), estimate_in_(estimate), out_(std::move(out)) {
  frames_.pool().filled().set_wakeup(&wakeup());  // real-time runtime: a frame wakes the task
  if (arena_mb > 0) arena_ = std::make_unique<heap::Arena>("tag_detector", heap::megabytes(arena_mb));
}

void TagDetectorTask::step(const Tick& tick) {
  msg::StateEstimate e;
  while (estimate_in_.pop(e)) history_.push(e);
  msg::CameraFrame frame;
  if (!frames_.take_latest(tick.now_ns, frame)) return;
  ++stats_.frames;
  const int64_t t0 = monotonic_now_ns();
  // The first frame on the heap: the libraries allocate their lasting state (OpenCV's per-thread
  // buffers, libapriltag's profile) on first use, and that must not sit in the frame arena.
  const heap::ArenaScope frame_memory(stats_.frames > 1 ? arena_.get() : nullptr);
  const perception::GrayImageView view{frame.width, frame.height, frame.stride, frames_.pool().data(frame.slot)};
  const perception::TagDetectResult r = detector_.detect(view, found_);
  // The pad carries one large tag and possibly a small nested one (tag_pose.hpp): take the
  // detection with the largest decision margin whose pose is consistent.
  const perception::TagDetection* best = nullptr;
  perception::TagPose best_pose;
  for (int i = 0; i < r.count; ++i) {
    const auto& d = found_[static_cast<size_t>(i)];
    const perception::TagPose pose = perception::estimate_tag_pose(d, camera_, pose_);
    if (!pose.ok) {
      ++stats_.rejected;
      continue;
    }
    if (best == nullptr || d.decision_margin > best->decision_margin) {
      best = &d;
      best_pose = pose;
    }
  }
  frames_.pool().release(frame.slot);
  const msg::StateEstimate* x = history_.at(frame.header.stamp_ns, kMaxEstimateAge);
  if (best != nullptr && x == nullptr) ++stats_.no_estimate;
  if (best != nullptr && x != nullptr) {
    const perception::TagInWorld w = perception::tag_in_world(x->p_WB, x->q_WB, camera_.p_BC_m, camera_.R_BC(), best_pose);
    msg::TargetDetection out;
    out.header = frame.header;
    out.p_W = w.p_W;
    out.distance_m = best_pose.p_C.norm();
    out.reprojection_px = best_pose.reprojection_error_px;
    out.id = best->id;
    out_.publish(tick.now_ns, out);
    ++stats_.detections;
  }
  stats_.detect_ns.record(monotonic_now_ns() - t0);
}

}  // namespace swiftlet::tasks
