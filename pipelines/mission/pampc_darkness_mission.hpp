// SPDX-License-Identifier: Apache-2.0
// The `pampc_darkness` mission (B.5.2, Fig. B.8/B.9), 50 Hz: a dark room with two light spots, the
// only features the VIO can track. Idle → Takeoff (min-jerk to the track start, the middle of the
// first side) → Hover (settle) → Track (laps of a rectangle through four waypoints, counter-
// clockwise, with a C2 speed ramp at either end, no heading: heading_free) → Hover → done.
// The point of interest is the spot nearer to where the reference will be lookahead_s ahead, so
// it switches along the track (B.9: first one spot, further down the track the one behind the
// wall). The wall itself is the simulator's (occlusion); the mission only names the spots.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/track_phases.hpp"
#include "pipelines/mission/reference_building.hpp"

namespace swiftlet::mission {

struct PampcDarknessParams {
  double idle_s = 1.0;
  Eigen::Vector3d corner_W = Eigen::Vector3d(0.0, 0.0, 1.5);  // first waypoint; its z is the altitude
  Eigen::Vector2d sides_m = Eigen::Vector2d(4.0, 3.0);        // along +x, then +y
  double corner_m = 1.0;       // each turn starts this far before its waypoint and ends this far after
  double speed_mps = 1.5;
  int laps = 1;
  double ramp_s = 1.5;
  Eigen::Vector3d spot_a_W = Eigen::Vector3d(3.0, 1.5, 0.0);  // light spots (features) in W
  Eigen::Vector3d spot_b_W = Eigen::Vector3d(1.0, 1.5, 0.0);
  double lookahead_s = 0.5;    // the point of interest is the spot nearer the reference this far ahead
  // A vertical wall (cardboard, B.9) standing on the segment from → to, wall_height_m tall; it
  // occludes spots in the simulator (camera visibility), 0 height = no wall.
  Eigen::Vector3d wall_from_W = Eigen::Vector3d(2.0, 0.9, 0.0);
  Eigen::Vector3d wall_to_W = Eigen::Vector3d(2.0, 2.1, 0.0);
  double wall_height_m = 1.0;
  double takeoff_time_s = 3.0;
  double settle_s = 1.5;
  double final_hover_s = 1.0;
  double window_s = 2.2;       // fitted preview: the MPC's 2 s horizon plus the mission period and margin

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("corner_W", corner_W, -1e3, 1e3, "first waypoint of the rectangle (z: altitude), m");
    v.num("sides_m", sides_m, 0.5, 100.0, "rectangle sides along +x and +y from corner_W, m");
    v.num("corner_m", corner_m, 0.05, 50.0, "distance from a waypoint where its turn starts and ends, m");
    v.num("speed_mps", speed_mps, 0.2, 5.0, "speed along the track, m/s");
    v.num("laps", laps, 1, 100, "number of laps");
    v.num("ramp_s", ramp_s, 0.2, 20.0, "speed ramp-up and ramp-down time, s");
    v.num("spot_a_W", spot_a_W, -1e3, 1e3, "first light spot in W, m");
    v.num("spot_b_W", spot_b_W, -1e3, 1e3, "second light spot in W, m");
    v.num("lookahead_s", lookahead_s, 0.0, 5.0, "look-ahead of the point-of-interest choice, s");
    v.num("wall_from_W", wall_from_W, -1e3, 1e3, "wall's bottom edge start in W (sim occlusion), m");
    v.num("wall_to_W", wall_to_W, -1e3, 1e3, "wall's bottom edge end in W, m");
    v.num("wall_height_m", wall_height_m, 0.0, 100.0, "wall height, m (0: no wall)");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration to the track start, s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover at the track start before the laps, s");
    v.num("final_hover_s", final_hover_s, 0.0, 60.0, "hover after the laps before the mission ends, s");
    v.num("window_s", window_s, 0.5, 10.0, "preview window of each published segment, s");
  }
  template <class R> void valid(R& report) const {
    if (2.0 * corner_m > std::min(sides_m.x(), sides_m.y())) {
      report("corner_m", "turns must fit the sides (at most half the shorter side)");
    }
  }
};

// The track: the rectangle's sides joined by C2 turns. A turn rotates the path direction by 90°
// with the quintic smoothstep in arc length, ψ = ψ_in + π/2 · S(u), so curvature is continuous
// and zero where it meets a side; by the symmetry of S a turn displaced by d = S_c ∫₀¹ cos(π/2 S)
// along both sides, so it starts d before the waypoint and ends d after it. Arc length from the
// middle of the first side; positions inside a turn by 8-point Gauss–Legendre quadrature.
class RoundedRectangle {
 public:
  RoundedRectangle(const Eigen::Vector3d& corner_W, const Eigen::Vector2d& sides_m, double corner_m);
  double lap_m() const { return lap_m_; }
  Eigen::Vector3d position(double arc_m) const;  // any arc length, wrapping every lap
  double max_curvature_1pm() const;

 private:
  struct Piece {
    double arc0_m = 0.0;  // where it starts
    double length_m = 0.0;
    Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
    double psi_in = 0.0;  // path direction at its start
    bool turn = false;
  };
  std::array<Piece, 9> pieces_{};
  double turn_m_ = 0.0;  // arc length of a turn, S_c
  double lap_m_ = 0.0;
  double z_ = 0.0;
};

class PampcDarknessMission final : public Mission {
 public:
  explicit PampcDarknessMission(const PampcDarknessParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;
  msg::MissionMode mode() const { return phases_.mode(); }
  const RoundedRectangle& track() const { return track_; }
  const RestToRestProfile& profile() const { return profile_; }
  Eigen::Vector3d track_W(double tau_s) const { return track_.position(profile_.arc_m(tau_s)); }
  const Eigen::Vector3d& spot_for(const Eigen::Vector3d& p_W) const;  // the nearer spot

 private:

  PampcDarknessParams params_;
  RoundedRectangle track_;
  RestToRestProfile profile_;
  TrackPhases phases_;
  double yaw_ = 0.0;  // for the position-controller fallback: the heading at take-off
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
