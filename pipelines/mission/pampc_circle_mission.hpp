// SPDX-License-Identifier: Apache-2.0
// The `pampc_circle` mission (B.5.2, circular flight), 50 Hz: Idle → Takeoff (min-jerk to the
// circle's start, the point on it nearest the start position) → Hover (settle) → Track (laps
// around the point of interest, counter-clockwise, speed ramped up and down with a C2 profile,
// heading facing the point of interest: the natural orbit reference the perception-unaware
// baseline flies too) → Hover at the start point → done. In Track each step publishes a quintic
// fitted to the circle over the MPC's preview window (fit_quintic_segment), with has_poi.
#pragma once
#include <cstdint>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/track_phases.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

struct PampcCircleParams {
  double idle_s = 1.0;
  Eigen::Vector3d poi_W = Eigen::Vector3d(0.0, 0.0, 0.3);  // centroid of the features (B.5.2: boxes)
  double radius_m = 2.0;       // circle around the point of interest's vertical
  double height_m = 1.5;       // circle altitude in W
  double speed_mps = 3.0;      // B.5.2: 1 to 3 m/s
  int laps = 1;
  double ramp_s = 1.5;         // speed ramp at either end, within the laps
  double takeoff_time_s = 3.0;
  double settle_s = 1.0;       // hover at the start point before the laps
  double final_hover_s = 1.0;  // hover after the laps, then done
  double window_s = 2.2;       // fitted preview: the MPC's 2 s horizon plus the mission period and margin

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("poi_W", poi_W, -1e3, 1e3, "point of interest (feature centroid) in W, m");
    v.num("radius_m", radius_m, 0.3, 50.0, "circle radius about the point of interest, m");
    v.num("height_m", height_m, 0.3, 50.0, "circle altitude in W, m");
    v.num("speed_mps", speed_mps, 1.0, 3.0, "speed along the circle (B.5.2: 1 to 3), m/s");
    v.num("laps", laps, 1, 100, "number of laps");
    v.num("ramp_s", ramp_s, 0.2, 20.0, "speed ramp-up and ramp-down time, s");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration to the circle start, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover at the circle start before the laps, s");
    v.num("final_hover_s", final_hover_s, 0.0, 60.0, "hover after the laps before the mission ends, s");
    v.num("window_s", window_s, 0.5, 10.0, "preview window of each published segment, s");
  }
  // The ramps run within the laps.
  template <class R> void valid(R& report) const {
    const double laps_m = 2.0 * std::numbers::pi * radius_m * laps;
    if (laps_m < speed_mps * ramp_s) {
      report("ramp_s", "the speed ramps (" + std::to_string(speed_mps * ramp_s) + " m) exceed the laps' " +
                           std::to_string(laps_m) + " m");
    }
  }
};

class PampcCircleMission final : public Mission {
 public:
  explicit PampcCircleMission(const PampcCircleParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;
  msg::MissionMode mode() const { return phases_.mode(); }
  // The reference in Track, τ seconds after the laps began.
  Eigen::Vector3d circle_W(double tau_s) const;
  double phi(double tau_s) const;  // its angle about the point of interest, unwrapped
  const RestToRestProfile& profile() const { return profile_; }

 private:
  msg::ReferenceSegment with_poi(msg::ReferenceSegment seg) const;

  PampcCircleParams params_;
  RestToRestProfile profile_;
  TrackPhases phases_;
  double phi0_rad_ = 0.0;  // angle of the start point about the point of interest
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
