// SPDX-License-Identifier: Apache-2.0
// The frame of the missions that fly one track between two hovers (pampc_circle, pampc_darkness):
// Idle (until the estimate has been valid for idle_s) → Takeoff (takeoff_s) → Hover (settle_s) →
// Track (until the mission calls finish_track) → Hover (final_hover_s) → done, in the air. The
// mission builds the references; this decides when each phase starts and ends, once.
#pragma once
#include <cstdint>

#include "core/msg/state_estimate.hpp"
#include "pipelines/mission/mode_clock.hpp"

namespace swiftlet::mission {

struct TrackPhaseTimes {
  double idle_s = 1.0;
  double takeoff_s = 3.0;
  double settle_s = 1.0;
  double final_hover_s = 1.0;
};

class TrackPhases {
 public:
  // What this step began, for the mission to plan: the take-off, or the hover at its end.
  enum class Began { Nothing, Takeoff, SettleHover };

  // Call first in every step: advances Idle, Takeoff and Hover on the mode's time at the step's
  // start. While idle, Began::Nothing with idle() true.
  Began advance(const msg::StateEstimate& x, int64_t t_ns, const TrackPhaseTimes& times) {
    clock_.begin_step();
    const double t_mode = clock_.in_mode_s(t_ns);
    switch (clock_.mode()) {
      case msg::MissionMode::Idle:
        if (idle_.passed(x, t_ns, times.idle_s)) {
          clock_.enter(msg::MissionMode::Takeoff, t_ns);
          return Began::Takeoff;
        }
        break;
      case msg::MissionMode::Takeoff:
        if (t_mode >= times.takeoff_s) {
          clock_.enter(msg::MissionMode::Hover, t_ns);
          return Began::SettleHover;
        }
        break;
      case msg::MissionMode::Hover:
        if (final_hover_) {
          done_ = done_ || t_mode >= times.final_hover_s;
        } else if (t_mode >= times.settle_s) {
          clock_.enter(msg::MissionMode::Track, t_ns);
        }
        break;
      default:
        break;
    }
    return Began::Nothing;
  }
  // The track is flown: hover until done.
  void finish_track(int64_t t_ns) {
    final_hover_ = true;
    clock_.enter(msg::MissionMode::Hover, t_ns);
  }

  msg::MissionMode mode() const { return clock_.mode(); }
  bool idle() const { return clock_.mode() == msg::MissionMode::Idle; }
  bool tracking() const { return clock_.mode() == msg::MissionMode::Track; }
  bool hovering() const { return clock_.mode() == msg::MissionMode::Hover; }
  bool final_hover() const { return final_hover_; }
  double track_time_s(int64_t t_ns) const { return clock_.in_mode_s(t_ns); }  // while tracking
  Mission::Output output(const msg::ReferenceSegment& reference) const { return clock_.output(reference, done_); }

 private:
  ModeClock clock_;
  IdleGate idle_;
  bool final_hover_ = false;
  bool done_ = false;
};

}  // namespace swiftlet::mission
