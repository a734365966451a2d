// SPDX-License-Identifier: Apache-2.0
// Mission kit `dodge`: hover or fly to a goal while objects are thrown at the vehicle; the event
// camera sees them and the avoidance dodges them (App. D)
#include <algorithm>
#include <cmath>

#include "core/msg/gravity.hpp"
#include "pipelines/analysis/latency_model.hpp"
#include "pipelines/mission/dodge_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"

namespace swiftlet::tasks::kits {

constexpr const char* kSections[] = {"event_detector", "stereo_match", "avoidance"};

// The governor's model inputs that follow from the rest of the configuration, where left 0: the
// sensing range of the event camera for the known obstacle size (C.10 with N = 10 Δu, Δu = 1 px:
// C.11.1), no further than the detector reaches; the lateral acceleration of the avoidance's
// tilt limit, g tan(max_tilt).
std::unique_ptr<mission::Mission> make_dodge(const FlightConfig& cfg) {
  mission::DodgeMissionParams p = cfg.mission_as<mission::DodgeMissionParams>();
  mission::SpeedGovernorParams& g = p.governor;
  if (g.range_m <= 0.0) {
    const msg::CameraDescription& cam = cfg.vehicle.event_camera.mono;
    const analysis::ImageGeometry image{.fov_rad = 2.0 * std::atan(0.5 * cam.width_px / cam.fx_px),
                                        .resolution_px = static_cast<double>(cam.width_px)};
    const double size_m = cfg.event_detector.obstacle_size_m;
    g.range_m = size_m > 0.0 ? std::min(cfg.event_detector.max_depth_m, analysis::event_sensing_range_m(size_m, 1.0, image))
                             : cfg.event_detector.max_depth_m;
  }
  if (g.accel_mps2 <= 0.0) g.accel_mps2 = kGravity_mps2 * std::tan(cfg.avoidance.max_tilt_rad);
  return std::make_unique<mission::DodgeMission>(p);
}

extern const MissionKit dodge;
const MissionKit dodge{
    .name = "dodge",
    .section = "dodge",
    .summary = "hover or fly to a goal and dodge objects thrown at the vehicle, seen by the event camera (App. D)",
    .make_params = params_of<mission::DodgeMissionParams>,
    .make = make_dodge,
    .needs =
        [](const FlightConfig& cfg) {
          const mission::DodgeMissionParams& p = cfg.mission_as<mission::DodgeMissionParams>();
          const bool external = p.detector == mission::DodgeMissionParams::Detector::External;
          return MissionNeeds{.event_detector = !external, .external_obstacles = external, .avoidance = p.enabled};
        },
    .sections = kSections,
};

}  // namespace swiftlet::tasks::kits
