// SPDX-License-Identifier: Apache-2.0
// Bookkeeping the mission state machines share (DESIGN §3): the current mode, when it was
// entered and whether it changed during this step (ModeClock), and the wait on the ground until
// the estimate has been valid for idle_s without a break before arming (IdleGate).
#pragma once
#include <cstdint>

#include "core/msg/mission_status.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::mission {

class IdleGate {
 public:
  // True once x has been valid for idle_s; an invalid estimate restarts the wait.
  bool passed(const msg::StateEstimate& x, int64_t t_ns, double idle_s) {
    if (!x.valid) {
      first_valid_ns_ = -1;
      return false;
    }
    if (first_valid_ns_ < 0) first_valid_ns_ = t_ns;
    return ns_to_s(t_ns - first_valid_ns_) >= idle_s;
  }

 private:
  int64_t first_valid_ns_ = -1;
};

class ModeClock {
 public:
  void begin_step() { changed_ = false; }
  void enter(msg::MissionMode mode, int64_t t_ns) {
    mode_ = mode;
    entered_ns_ = t_ns;
    changed_ = true;
  }
  // Overrides whether this step counts as a change (a new phase under the same mode is none).
  void keep_changed(bool changed) { changed_ = changed; }
  msg::MissionMode mode() const { return mode_; }
  bool changed() const { return changed_; }
  int64_t entered_ns() const { return entered_ns_; }
  double in_mode_s(int64_t t_ns) const { return ns_to_s(t_ns - entered_ns_); }
  // A step's output: the reference to follow now, the mode and whether it changed.
  Mission::Output output(const msg::ReferenceSegment& reference, bool done) const {
    Mission::Output out;
    out.reference = reference;
    out.mode = mode_;
    out.mode_changed = changed_;
    out.done = done;
    return out;
  }

 private:
  msg::MissionMode mode_ = msg::MissionMode::Idle;
  int64_t entered_ns_ = 0;
  bool changed_ = false;
};

}  // namespace swiftlet::mission
