// SPDX-License-Identifier: Apache-2.0
// The `fold_hover` mission (E.4.3, Table E.1): take off in the vehicle's initial morphology, then
// for each morphology of the sequence fold (or unfold) to it in the air and hover hold_s in it;
// unfold to X and land. The take-off, hover and landing are the `hover` mission's (it runs
// inside with the schedule's total hover time); this machine adds the arm targets and reports
// Fold / Unfold while the arms move (transition_s each, the rate loop walking them there), Hover
// while they hold.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pipelines/mission/hover_mission.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::mission {

struct FoldHoverMissionParams {
  // Space-separated morphologies (X, H, O, T, random, or "a1,a2,a3,a4" in degrees), in order.
  std::string sequence = "X T H O random";
  double hold_s = 60.0;          // hover in each (Table E.1: 60 s)
  double transition_s = 3.0;     // from the start of a fold to the start of the next hold
  double idle_s = 1.0;
  double takeoff_height_m = 1.5;
  double takeoff_time_s = 3.0;
  double land_time_s = 3.0;

  template <class V> void visit(V& v) {
    v.text("sequence", sequence, "morphologies to hover in, space-separated: X H O T random or 'a1,a2,a3,a4' (deg)");
    v.num("hold_s", hold_s, 1.0, 3600.0, "hover time in each morphology, s");
    v.num("transition_s", transition_s, 0.5, 60.0, "time allowed for each fold or unfold, s");
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("takeoff_height_m", takeoff_height_m, 0.2, 50.0, "take-off and hover height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("land_time_s", land_time_s, 0.5, 60.0, "descent time to the approach height, s");
  }
};

struct FoldPhase {
  std::string name;                 // as in the sequence (a random one: "random")
  std::array<double, 4> theta_rad;  // resolved
};

class FoldHoverMission final : public Mission {
 public:
  // `phases`: the sequence resolved (kit: tasks/missions/fold_hover.cpp); `initial` the arm
  // angles the vehicle starts in, and lands in after the last phase.
  FoldHoverMission(const FoldHoverMissionParams& params, std::vector<FoldPhase> phases,
                   const std::array<double, 4>& initial_rad);
  Output step(const Inputs& in, int64_t t_ns) override;
  const std::vector<FoldPhase>& phases() const { return phases_; }

 private:
  static HoverMissionParams hover_params(const FoldHoverMissionParams& p, size_t n_phases);

  FoldHoverMissionParams params_;
  std::vector<FoldPhase> phases_;
  std::array<double, 4> initial_rad_;
  HoverMission hover_;
  msg::MissionMode shown_ = msg::MissionMode::Idle;
  int64_t hover_entered_ns_ = 0;
};

}  // namespace swiftlet::mission
