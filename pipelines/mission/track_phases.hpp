// SPDX-License-Identifier: Apache-2.0
// The frame of the missions that fly one track between two hovers (pampc_circle, pampc_darkness,
// dodge): Idle (until the estimate has been valid for idle_s) → Takeoff (takeoff_s) → Hover
// (settle_s) → Track (until the mission calls finish_track) → Hover (final_hover_s) → done, in the
// air. The mission builds the references; this decides when each phase starts and ends, once.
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

  // track_mode: the mode the track phase reports (Track; the dodge mission's FlyToGoal, or Hover
  // when its "track" is a hold).
  explicit TrackPhases(msg::MissionMode track_mode = msg::MissionMode::Track) : track_mode_(track_mode) {}

  // Call first in every step: advances Idle, Takeoff and the settling hover on the phase's time at
  // the step's start. While idle, Began::Nothing with idle() true.
  Began advance(const msg::StateEstimate& x, int64_t t_ns, const TrackPhaseTimes& times) {
    clock_.begin_step();
    const double t_phase = clock_.in_mode_s(t_ns);
    switch (phase_) {
      case Phase::Idle:
        if (idle_.passed(x, t_ns, times.idle_s)) {
          enter(Phase::Takeoff, msg::MissionMode::Takeoff, t_ns);
          return Began::Takeoff;
        }
        break;
      case Phase::Takeoff:
        if (t_phase >= times.takeoff_s) {
          enter(Phase::Settle, msg::MissionMode::Hover, t_ns);
          return Began::SettleHover;
        }
        break;
      case Phase::Settle:
        if (t_phase >= times.settle_s) enter(Phase::Track, track_mode_, t_ns);
        break;
      case Phase::Final:
        done_ = done_ || t_phase >= times.final_hover_s;
        break;
      case Phase::Track:
        break;
    }
    return Began::Nothing;
  }
  // The track is flown: hover until done.
  void finish_track(int64_t t_ns) { enter(Phase::Final, msg::MissionMode::Hover, t_ns); }

  msg::MissionMode mode() const { return clock_.mode(); }
  bool idle() const { return phase_ == Phase::Idle; }
  bool tracking() const { return phase_ == Phase::Track; }
  bool hovering() const { return phase_ == Phase::Settle || phase_ == Phase::Final; }
  bool final_hover() const { return phase_ == Phase::Final; }
  double track_time_s(int64_t t_ns) const { return clock_.in_mode_s(t_ns); }  // while tracking
  Mission::Output output(const msg::ReferenceSegment& reference) const { return clock_.output(reference, done_); }

 private:
  enum class Phase { Idle, Takeoff, Settle, Track, Final };
  void enter(Phase phase, msg::MissionMode mode, int64_t t_ns) {
    // The clock marks a change only when the mode does (a hold labelled Hover after the settle).
    const bool same = mode == clock_.mode();
    phase_ = phase;
    clock_.enter(mode, t_ns);
    if (same) clock_.keep_changed(false);
  }

  msg::MissionMode track_mode_;
  Phase phase_ = Phase::Idle;
  ModeClock clock_;
  IdleGate idle_;
  bool done_ = false;
};

}  // namespace swiftlet::mission
