// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/tour_mission.hpp"

namespace swiftlet::mission {

TourMission::TourMission(const TourMissionParams& params, const msg::GapDescription& gap,
                         const msg::VehicleDescription& vehicle, const std::array<double, 4>* forced)
    : gap_leg_(params.fold_gap, gap, vehicle, forced, FoldGapMission::End::Hover), landing_leg_(params.landing),
      unfolded_rad_(vehicle.theta_rad) {}

Mission::Output TourMission::step(const Inputs& in, int64_t t_ns) {
  Output out;
  if (leg_ == Leg::Gap) {
    out = gap_leg_.step(in, t_ns);
    if (out.done) {
      // Hand over in the air, where the gap leg holds: the landing leg climbs from there.
      leg_ = Leg::Landing;
      handover_ns_ = t_ns;
      landing_leg_.climb_from(gap_leg_.landing_spot_W(), gap_leg_.ground_z(), gap_leg_.yaw(), t_ns);
    }
  }
  if (leg_ == Leg::Landing) {
    out = landing_leg_.step(in, t_ns);
    out.commands_arms = true;
    out.arm_target_rad = unfolded_rad_;
  }
  // A leg's clock only knows its own changes; the hand-over is one too.
  out.mode_changed = out.mode_changed || out.mode != last_mode_;
  last_mode_ = out.mode;
  return out;
}

}  // namespace swiftlet::mission
