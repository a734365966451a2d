// SPDX-License-Identifier: Apache-2.0
// Mission kit `track`: fly a recorded trajectory (TUM file, `track.file`) as the reference.
#include <filesystem>

#include "pipelines/mission/track_mission.hpp"
#include "tasks/flight_config.hpp"
#include "tasks/mission_kit.hpp"
#include "tasks/trajectory_file.hpp"

namespace swiftlet::tasks::kits {

namespace {

// The section's parameters and the trajectory they name, read once at start-up.
struct TrackKitParams {
  mission::TrackMissionParams track;
  mission::SampledTrajectory trajectory;
  template <class V> void visit(V& v) { track.visit(v); }
};

// A relative track.file is resolved against base_dir and stored absolute, so a recording's
// /config finds it again.
void load_trajectory(FlightConfig& cfg, const std::string& base_dir, const ParamReport& report) {
  auto& p = cfg.mission_as<TrackKitParams>();
  if (p.track.file.empty()) {
    report("track.file", "the track mission needs a trajectory file");
    return;
  }
  std::filesystem::path path(p.track.file);
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  p.track.file = std::filesystem::absolute(path).lexically_normal().string();
  std::string err;
  if (!load_tum_trajectory(p.track.file, p.trajectory, err)) {
    report("track.file", err);
    return;
  }
  if (!mission::track_window_fits(p.track, p.trajectory)) {
    report("track.track_s", "start_s + track_s + window_s (" +
                                std::to_string(p.track.start_s + p.track.track_s + p.track.window_s) +
                                " s) runs past the trajectory's " +
                                std::to_string(p.trajectory.t_end() - p.trajectory.t_begin()) + " s");
  }
}

}  // namespace

extern const MissionKit track;
const MissionKit track{
    .name = "track",
    .section = "track",
    .summary = "track a recorded trajectory with the MPC (default: the UZH-FPV flight)",
    .make_params = params_of<TrackKitParams>,
    .make = [](const FlightConfig& cfg) -> std::unique_ptr<mission::Mission> {
      const auto& p = cfg.mission_as<TrackKitParams>();
      return std::make_unique<mission::TrackMission>(p.track, p.trajectory);
    },
    .prepare = load_trajectory,
};

}  // namespace swiftlet::tasks::kits
