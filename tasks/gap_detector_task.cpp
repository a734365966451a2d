// SPDX-License-Identifier: Apache-2.0
#include "tasks/gap_detector_task.hpp"

#include "core/clock.hpp"

namespace swiftlet::tasks {

GapDetectorTask::GapDetectorTask(perception::GapDetector& detector, const perception::GapPoseParams& params,
                                 const msg::CameraDescription& camera, const msg::GapDescription& gap, FramePool& frames,
                                 std::vector<Channel<msg::PoseMeasurement>*> out)
    : detector_(detector), pose_(params, camera, gap), frames_(frames), out_(std::move(out)) {
  frames_.pool().filled().set_wakeup(&wakeup());  // real-time runtime: a frame wakes the task
}

void GapDetectorTask::step(const Tick& tick) {
  msg::CameraFrame frame;
  if (!frames_.take_latest(tick.now_ns, frame)) return;
  ++stats_.frames;
  const int64_t t0 = monotonic_now_ns();
  const perception::GrayImageView view{frame.width, frame.height, frame.stride, frames_.pool().data(frame.slot)};
  const bool ok = detector_.detect(view, found_);
  frames_.pool().release(frame.slot);
  if (ok) {
    msg::PoseMeasurement z = pose_.body_pose(found_, frame.header);
    out_.publish(tick.now_ns, z);
    ++stats_.detections;
    if (found_.from_roi) ++stats_.from_roi;
  }
  stats_.detect_ns.record(monotonic_now_ns() - t0);
}

}  // namespace swiftlet::tasks
