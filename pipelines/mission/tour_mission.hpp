// SPDX-License-Identifier: Apache-2.0
// The `tour` mission (issue 09; App. E and F in one flight): the one state machine that switches
// between folding, exploration, tracking and landing. It runs two legs, each the mission state
// machine that flies that part alone, and hands over between them in the air:
//   gap leg     (FoldGapMission, End::Hover): Idle → Takeoff → GapApproach → Fold → GapTraverse
//               → Hover → Unfold → Hover at the landing spot beyond the gap (done: hand over);
//   landing leg (LandingMission from the air): Takeoff (climb to the exploration height) →
//               Explore → Track → Land → Landed, on the moving platform beyond the gap.
// The modes it reports are the running leg's, so the status, the trace and `swiftlet report`'s
// mode timeline show the whole tour. The arms follow the gap leg, then stay in the vehicle's
// own morphology (the one the landing was tuned in).
#pragma once
#include <array>
#include <cstdint>

#include "core/msg/gap_description.hpp"
#include "core/msg/vehicle.hpp"
#include "pipelines/mission/fold_gap_mission.hpp"
#include "pipelines/mission/landing_mission.hpp"
#include "pipelines/mission/mission.hpp"

namespace swiftlet::mission {

struct TourMissionParams {
  FoldGapMissionParams fold_gap;
  LandingMissionParams landing;

  template <class V> void visit(V& v) {
    v.section("fold_gap", fold_gap);
    v.section("landing", landing);
  }
};

class TourMission final : public Mission {
 public:
  enum class Leg { Gap, Landing };
  // `forced`: fold_gap.force_morphology resolved (nullptr: the gap leg chooses).
  TourMission(const TourMissionParams& params, const msg::GapDescription& gap, const msg::VehicleDescription& vehicle,
              const std::array<double, 4>* forced);
  Output step(const Inputs& in, int64_t t_ns) override;

  Leg leg() const { return leg_; }
  const FoldGapMission& gap_leg() const { return gap_leg_; }
  const LandingMission& landing_leg() const { return landing_leg_; }
  // When the landing leg took over (-1: not yet).
  int64_t handover_ns() const { return handover_ns_; }

 private:
  FoldGapMission gap_leg_;
  LandingMission landing_leg_;
  std::array<double, 4> unfolded_rad_{};
  Leg leg_ = Leg::Gap;
  int64_t handover_ns_ = -1;
  msg::MissionMode last_mode_ = msg::MissionMode::Idle;
};

}  // namespace swiftlet::mission
