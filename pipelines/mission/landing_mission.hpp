// SPDX-License-Identifier: Apache-2.0
// The `landing` mission's state machine (App. F.2.6, Fig. F.6), run by the 50 Hz mission task:
//   Idle → Takeoff (min-jerk climb to the exploration height)
//        → Explore (lawnmower over the known area at that height, F.2.6 "Exploration"; ends at the
//          first detection of the pad; after losing it, first a search where the platform EKF
//          predicts it)
//        → Track (platform EKF, F.2.3, from the detections; the candidate planner of F.2.4 towards
//          the predicted platform state track_height_m above the pad at 50 Hz; back to Explore if
//          the pad is not seen for lost_s)
//        → Land (above the pad with matched velocity for land_hold_s: descend at a fixed speed
//          while following the pad's predicted motion in x, y; back to Track if the pad has not
//          been seen for land_lost_s while still above blind_height_m, or the platform EKF
//          sees it manoeuvre)
//        → Landed (motors off once the rangefinder reads below touchdown_range_m).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/msg/time.hpp"
#include "pipelines/estimation/platform_ekf.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/mode_clock.hpp"
#include "pipelines/planning/landing_planner.hpp"

namespace swiftlet::mission {

struct LandingMissionParams {
  double idle_s = 1.0;
  double explore_height_m = 4.0;      // above the start point
  double takeoff_time_s = 3.0;
  Eigen::Vector3d area_lo_W = Eigen::Vector3d(-10.0, -10.0, 0.0);  // the known area (F.2.6), x-y
  Eigen::Vector3d area_hi_W = Eigen::Vector3d(10.0, 10.0, 0.0);
  double lawnmower_spacing_m = 5.0;   // distance between exploration rows
  double explore_speed_mps = 2.5;     // mean speed between waypoints
  double track_height_m = 1.5;        // above the pad while tracking
  // Approach from the exploration height: the aim point's height falls from explore_height_m
  // (far) to track_height_m (near) with the horizontal distance to the pad, so the wide footprint
  // keeps the pad in view while the vehicle is still catching up.
  double approach_far_m = 4.0;
  double approach_near_m = 1.0;
  double climb_after_s = 0.5;         // pad unseen this long while tracking: aim high again
  double land_xy_tol_m = 0.2;         // "above the platform" …
  double land_vel_tol_mps = 0.3;      // … "and moving at the same velocity" …
  double land_hold_s = 0.5;           // … for this long → Land
  double descent_speed_mps = 0.5;
  double touchdown_range_m = 0.1;     // motors off below this rangefinder reading
  double lost_s = 3.0;                // no detection for this long while tracking → Explore
  // The descent is blind only at the end: above blind_height_m, a pad unseen for land_lost_s
  // aborts it (back to Track, climbing) — a wrong prediction would otherwise land beside the pad.
  double land_lost_s = 0.5;
  double blind_height_m = 0.35;
  // A rangefinder reading this much longer than the estimated height above the pad means the
  // beam misses the pad (it sees the ground beside it): the descent is aborted, not finished.
  double off_pad_range_m = 0.1;
  // … judged only while the beam's hit point (along -z_B from the estimated pose) is this close,
  // horizontally, to the vehicle: from high up, a tilted beam legitimately reaches past the edge.
  double off_pad_beam_offset_m = 0.5;
  // A pad that starts to turn differently (the platform IMM's manoeuvre probability above this)
  // moves away from its prediction faster than the descent can follow: do not start the descent,
  // and abort it (at any height). 1 disables the check.
  double land_max_maneuver_prob = 0.2;
  planning::LandingPlannerParams planner;
  estimation::PlatformEkfParams platform_ekf;

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("explore_height_m", explore_height_m, 0.5, 50.0, "exploration height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("area_lo_W", area_lo_W, -1e4, 1e4, "known area, lower corner (x, y; z unused), m");
    v.num("area_hi_W", area_hi_W, -1e4, 1e4, "known area, upper corner (x, y; z unused), m");
    v.num("lawnmower_spacing_m", lawnmower_spacing_m, 0.5, 100.0, "distance between exploration rows, m");
    v.num("explore_speed_mps", explore_speed_mps, 0.2, 20.0, "mean speed between exploration waypoints, m/s");
    v.num("track_height_m", track_height_m, 0.2, 20.0, "height above the pad while tracking, m");
    v.num("approach_far_m", approach_far_m, 0.0, 100.0,
          "horizontal distance to the pad beyond which tracking aims at the exploration height, m");
    v.num("approach_near_m", approach_near_m, 0.0, 100.0,
          "horizontal distance to the pad within which tracking aims at track_height_m, m");
    v.num("climb_after_s", climb_after_s, 0.0, 60.0,
          "time without a detection after which tracking aims at the exploration height again, s");
    v.num("land_xy_tol_m", land_xy_tol_m, 0.01, 5.0, "horizontal distance to the pad that counts as above it, m");
    v.num("land_vel_tol_mps", land_vel_tol_mps, 0.01, 5.0, "velocity difference that counts as matched, m/s");
    v.num("land_hold_s", land_hold_s, 0.0, 10.0, "time above the pad, matched, before descending, s");
    v.num("descent_speed_mps", descent_speed_mps, 0.05, 5.0, "vertical speed of the landing descent, m/s");
    v.num("touchdown_range_m", touchdown_range_m, 0.01, 2.0, "rangefinder reading that stops the motors, m");
    v.num("lost_s", lost_s, 0.1, 60.0, "time without a detection that ends tracking, s");
    v.num("land_lost_s", land_lost_s, 0.05, 60.0, "time without a detection that aborts the descent, s");
    v.num("blind_height_m", blind_height_m, 0.0, 10.0,
          "height above the pad below which the descent continues without detections, m");
    v.num("off_pad_range_m", off_pad_range_m, 0.0, 10.0,
          "range beyond the estimated height above the pad that aborts the descent (beam on the ground), m");
    v.num("off_pad_beam_offset_m", off_pad_beam_offset_m, 0.0, 10.0,
          "the off-pad range check applies while the beam hits this close to below the vehicle, m");
    v.num("land_max_maneuver_prob", land_max_maneuver_prob, 0.0, 1.0,
          "platform manoeuvre probability above which the descent is not started or is aborted");
    v.section("planner", planner);
    v.section("platform_ekf", platform_ekf);
  }
};

// Boustrophedon rows over [lo, hi] in x-y at height z, rows along x spaced `spacing` in y, into
// `wps` (cleared first; two waypoints per row, lawnmower_rows() rows).
int lawnmower_rows(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing);
void lawnmower_waypoints(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double z, double spacing,
                         std::vector<Eigen::Vector3d>& wps);

class LandingMission final : public Mission {
 public:
  explicit LandingMission(const LandingMissionParams& params);
  Output step(const Inputs& in, int64_t t_ns) override;
  // Starts in the air instead of on the ground (a later leg of `tour`): the climb from from_W to
  // explore_height_m above ground_z (Takeoff), then as from the ground. Call before the first step.
  void climb_from(const Eigen::Vector3d& from_W, double ground_z, double yaw, int64_t t_ns);

  msg::MissionMode mode() const { return clock_.mode(); }
  const estimation::PlatformEkf& platform() const { return ekf_; }
  uint64_t replans() const { return replans_; }

 private:
  void on_detection(const msg::TargetDetection& d);
  size_t nearest_waypoint(const Eigen::Vector3d& p) const;
  void fly_to(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int64_t t_ns);
  void next_waypoint(const Eigen::Vector3d& from, int64_t t_ns);
  void track(const msg::StateEstimate& x, int64_t t_ns);
  double approach(const msg::StateEstimate& x, const estimation::PlatformPrediction& now, int64_t t_ns) const;
  // Time since the last accepted detection, s.
  double unseen_s(int64_t t_ns) const { return ns_to_s(t_ns - last_detection_ns_); }
  void descend(const estimation::PlatformPrediction& p, int64_t t_ns);

  LandingMissionParams params_;
  planning::LandingPlanner planner_;
  estimation::PlatformEkf ekf_;
  std::vector<Eigen::Vector3d> waypoints_;
  size_t next_wp_ = 0;
  ModeClock clock_;
  IdleGate idle_;
  int64_t last_detection_ns_ = -1;
  Eigen::Vector3d last_detection_W_ = Eigen::Vector3d::Zero();  // the pad where it was last seen
  int64_t matched_since_ns_ = -1;
  int64_t segment_end_ns_ = 0;
  double yaw_ = 0.0;
  double descent_z0_ = 0.0;  // height above the pad when the descent began
  double explore_z_W_ = 0.0;  // world height of the exploration rows
  std::optional<planning::LandingCandidate> executing_;
  msg::RangeSample range_;
  msg::ReferenceSegment ref_;
  uint64_t replans_ = 0;
};

}  // namespace swiftlet::mission
