// SPDX-License-Identifier: Apache-2.0
// A sim-only task that scores a mission against ground truth and ends the run (stop flag); one
// per mission (hover_scorer_task, gap_scorer_task). The summary reads its verdict and metrics.
#pragma once
#include <atomic>
#include <string>

#include <nlohmann/json.hpp>

#include "core/channel.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"

namespace swiftlet::sim {

// Scorers walk through the plant's truth samples (1 kHz) and judge each against the mission's
// output in force at its stamp: this replays one of the mission's channels (50 Hz) in step with
// them. Per scorer step: begin(), advance_to(truth stamp) for each sample, finish() — what is
// left then is newer than any truth seen so far and becomes current.
template <class Msg, int64_t (*StampOf)(const Msg&)>
class MissionReplay {
 public:
  explicit MissionReplay(Channel<Msg>& in) : in_(in) {}
  void begin() { have_next_ = in_.pop(next_); }
  void advance_to(int64_t t_ns) {
    while (have_next_ && StampOf(next_) <= t_ns) {
      current_ = next_;
      have_next_ = in_.pop(next_);
    }
  }
  void finish() {
    if (have_next_) current_ = next_;
    while (in_.pop(next_)) current_ = next_;
    have_next_ = false;
  }
  const Msg& current() const { return current_; }

 private:
  Channel<Msg>& in_;
  Msg current_{};
  Msg next_{};
  bool have_next_ = false;
};

// A reference segment is in force from its start; a status from its stamp.
inline int64_t segment_start_ns(const msg::ReferenceSegment& s) { return s.t0_ns; }
inline int64_t status_stamp_ns(const msg::MissionStatus& s) { return s.header.stamp_ns; }
using ReferenceReplay = MissionReplay<msg::ReferenceSegment, segment_start_ns>;
using StatusReplay = MissionReplay<msg::MissionStatus, status_stamp_ns>;

// Lost control, for the scorers of missions that never fly upside down: the body z axis points
// down, or the vehicle is below the ground.
inline bool upside_down_or_below_ground(const msg::StateEstimate& truth) {
  return (truth.q_WB * Eigen::Vector3d::UnitZ()).z() < 0.0 || truth.p_WB.z() < -0.5;
}
inline constexpr const char* kCrashedReason = "crashed: vehicle upside down or below ground";

// The end of a run as the hover-like scorers judge it: a crash ends it at once; the mission's
// done ends it half a second later (the summary then sees the vehicle at rest); the time limit
// without done fails it. step() returns true on the step that first saw done.
struct RunEnd {
  bool finished = false;
  bool crashed = false;
  int64_t finished_ns = -1;
  std::string failure_reason;

  void observe(const msg::StateEstimate& truth) {
    if (!upside_down_or_below_ground(truth)) return;
    crashed = true;
    if (failure_reason.empty()) failure_reason = kCrashedReason;
  }
  bool step(bool done, int64_t now_ns, int64_t time_limit_ns, std::atomic<bool>& stop) {
    const bool first = done && !finished;
    if (first) {
      finished = true;
      finished_ns = now_ns;
    }
    if (finished && now_ns - finished_ns >= kNsPerS / 2) stop.store(true);
    if (crashed) stop.store(true);
    if (now_ns >= time_limit_ns && !finished && failure_reason.empty()) {
      failure_reason = "time limit reached before the mission finished";
      stop.store(true);
    }
    return first;
  }
};

class ScorerTask : public Task {
 public:
  virtual bool success() const = 0;
  virtual std::string failure_reason() const = 0;  // empty on success
  virtual nlohmann::ordered_json metrics() const = 0;
};

}  // namespace swiftlet::sim
