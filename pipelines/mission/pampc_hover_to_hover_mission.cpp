// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/pampc_hover_to_hover_mission.hpp"

#include <cmath>

#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

PampcHoverToHoverMission::PampcHoverToHoverMission(const PampcHoverToHoverParams& params) : params_(params) {
  const Eigen::Vector3d d = params.p2_W - params.p1_W;
  yaw_ = std::hypot(d.x(), d.y()) > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0;
}

PampcHoverToHoverMission::Output PampcHoverToHoverMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  const auto with_poi = [this](msg::ReferenceSegment seg) {
    seg.poi_W = params_.poi_W;
    seg.has_poi = true;
    return seg;
  };
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        planning::AxisState3 from, to;
        from.p = x.p_WB;
        to.p = params_.p1_W;
        ref_ = min_jerk_segment(from, to, params_.takeoff_time_s, yaw_of(x.q_WB), yaw_, t_ns);
        yaw_ = ref_.yaw1_rad;
        clock_.enter(msg::MissionMode::Takeoff, t_ns);
      }
      break;
    case msg::MissionMode::Takeoff:
      if (t_mode >= params_.takeoff_time_s) {
        ref_ = with_poi(hold_segment(params_.p1_W, yaw_, t_ns, true));
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Hover:
      if (!done_ && t_mode >= params_.settle_s) {
        ref_ = with_poi(params_.jump == PampcHoverToHoverParams::Jump::Step
                            ? hold_segment(params_.p2_W, yaw_, t_ns, true)
                            : min_jerk_segment(params_.p1_W, params_.p2_W, params_.jump_time_s, yaw_, t_ns));
        clock_.enter(msg::MissionMode::Track, t_ns);
      }
      break;
    case msg::MissionMode::Track: {
      const double jump = params_.jump == PampcHoverToHoverParams::Jump::Step ? 0.0 : params_.jump_time_s;
      if (t_mode >= jump + params_.hold_s) {
        ref_ = with_poi(hold_segment(params_.p2_W, yaw_, t_ns, true));
        done_ = true;
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    }
    default:
      break;
  }
  return clock_.output(ref_, done_);
}

}  // namespace swiftlet::mission
