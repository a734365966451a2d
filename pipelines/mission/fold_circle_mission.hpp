// SPDX-License-Identifier: Apache-2.0
// The `fold_circle` mission (E.4.3: "transitions ... during hovering and dynamic trajectories"):
// fly laps of a horizontal circle (the `pampc_circle` mission's state machine runs inside, with
// the position controller) and, while flying, fold through the sequence (X → T → H → O by
// default) one morphology every interval_s; unfold to X in the final hover, then done. Reports
// Fold / Unfold for transition_s after each new arm target, else the circle mission's mode.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pipelines/mission/fold_hover_mission.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/pampc_circle_mission.hpp"

namespace swiftlet::mission {

struct FoldCircleMissionParams {
  PampcCircleParams circle = defaults();
  std::string sequence = "T H O";  // folded to in turn while flying, from the initial morphology
  double interval_s = 4.0;         // from the laps' start to the first fold, and between folds
  double transition_s = 1.5;       // reported as Fold / Unfold after each new target

  static PampcCircleParams defaults() {
    PampcCircleParams c;  // E.4.3: 2 m/s on a 1.5 m radius at 1.5 m
    c.poi_W = Eigen::Vector3d(0.0, 0.0, 0.3);
    c.radius_m = 1.5;
    c.height_m = 1.5;
    c.speed_mps = 2.0;
    c.laps = 4;
    c.ramp_s = 1.5;
    c.final_hover_s = 3.0;
    return c;
  }
  template <class V> void visit(V& v) {
    v.section("circle", circle);
    v.text("sequence", sequence, "morphologies folded to in turn while flying: X H O T random or 'a1,a2,a3,a4' (deg)");
    v.num("interval_s", interval_s, 0.5, 600.0, "time from the laps' start to the first fold and between folds, s");
    v.num("transition_s", transition_s, 0.1, 60.0, "time reported as Fold or Unfold after each new arm target, s");
  }
};

class FoldCircleMission final : public Mission {
 public:
  FoldCircleMission(const FoldCircleMissionParams& params, std::vector<FoldPhase> phases,
                    const std::array<double, 4>& initial_rad);
  Output step(const Inputs& in, int64_t t_ns) override;
  const std::vector<FoldPhase>& phases() const { return phases_; }
  const FoldCircleMissionParams& params() const { return params_; }

 private:
  FoldCircleMissionParams params_;
  std::vector<FoldPhase> phases_;
  std::array<double, 4> initial_rad_;
  PampcCircleMission circle_;
  std::array<double, 4> target_;
  int64_t target_since_ns_ = 0;
  int64_t track_since_ns_ = -1;
  bool laps_done_ = false;
  msg::MissionMode shown_ = msg::MissionMode::Idle;
};

}  // namespace swiftlet::mission
