// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/hover_mission.hpp"

#include <cmath>

#include "core/msg/time.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {


HoverMission::Output HoverMission::step(const Inputs& in, int64_t t_ns) {
  const msg::StateEstimate& x = in.estimate;
  clock_.begin_step();
  const double t_mode = clock_.in_mode_s(t_ns);
  switch (clock_.mode()) {
    case msg::MissionMode::Idle:
      ref_ = hold_segment(x.p_WB, yaw_of(x.q_WB), t_ns, false);
      if (idle_.passed(x, t_ns, params_.idle_s)) {
        start_W_ = x.p_WB;
        yaw_ = yaw_of(x.q_WB);
        const Eigen::Vector3d above = start_W_ + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
        hover_point_W_ = above + params_.waypoint_offset_m;
        ref_ = min_jerk_segment(start_W_, above, params_.takeoff_time_s, yaw_, t_ns);
        clock_.enter(msg::MissionMode::Takeoff, t_ns);
      }
      break;
    case msg::MissionMode::Takeoff:
      if (t_mode >= params_.takeoff_time_s) {
        const Eigen::Vector3d above = start_W_ + Eigen::Vector3d(0, 0, params_.takeoff_height_m);
        ref_ = (hover_point_W_ - above).norm() > 1e-6
                   ? min_jerk_segment(above, hover_point_W_, params_.transfer_time_s, yaw_, t_ns)
                   : hold_segment(hover_point_W_, yaw_, t_ns, true);
        clock_.enter(msg::MissionMode::Hover, t_ns);
      }
      break;
    case msg::MissionMode::Hover: {
      const double transfer = ref_.duration_s;
      if (t_mode >= transfer + params_.hover_time_s) {
        ref_ = land_.begin(hover_point_W_, start_W_.z(), yaw_, t_ns);
        clock_.enter(msg::MissionMode::Land, t_ns);
      }
      break;
    }
    case msg::MissionMode::Land:
      if (land_.step(x, t_ns, ref_)) clock_.enter(msg::MissionMode::Landed, t_ns);
      break;
    default:
      ref_.armed = false;
      break;
  }
  return clock_.output(ref_, clock_.mode() == msg::MissionMode::Landed);
}

}  // namespace swiftlet::mission
