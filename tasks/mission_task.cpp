// SPDX-License-Identifier: Apache-2.0
#include "tasks/mission_task.hpp"

#include <spdlog/spdlog.h>

namespace swiftlet::tasks {

void MissionTask::step(const Tick& tick) {
  estimate_in_.pop_latest(estimate_);
  if (sensors_.detections != nullptr) {
    msg::TargetDetection d;
    while (sensors_.detections->pop(d)) mission_.on_detection(d);
  }
  if (sensors_.range != nullptr) {
    msg::RangeSample r;
    while (sensors_.range->pop(r)) mission_.on_range(r);
  }
  const mission::Mission::Output o = mission_.step(estimate_, tick.now_ns);
  if (o.mode_changed) spdlog::info("t={:.3f} s mission mode -> {}", ns_to_s(tick.now_ns), msg::to_string(o.mode));
  msg::ReferenceSegment ref = o.reference;
  ref.header.seq = seq_;
  msg::MissionStatus status;
  status.header.stamp_ns = tick.now_ns;
  status.header.seq = seq_++;
  status.mode = o.mode;
  status.done = o.done;
  for (auto* ch : out_.reference) ch->push(ref);
  for (auto* ch : out_.status) ch->push(status);
  if (rec_status_ != nullptr) rec_status_->push(tick.now_ns, status);
  if (rec_reference_ != nullptr) rec_reference_->push(tick.now_ns, ref);
}

}  // namespace swiftlet::tasks
