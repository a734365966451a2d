// SPDX-License-Identifier: Apache-2.0
// A sim-only task that scores a mission against ground truth and ends the run (stop flag); one
// per mission (hover_scorer_task, gap_scorer_task). The summary reads its verdict and metrics.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "core/channel.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/reference.hpp"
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

class ScorerTask : public Task {
 public:
  virtual bool success() const = 0;
  virtual std::string failure_reason() const = 0;  // empty on success
  virtual nlohmann::ordered_json metrics() const = 0;
};

}  // namespace swiftlet::sim
