// SPDX-License-Identifier: Apache-2.0
// The `fold_gap` mission (E.4.4, Fig. E.1d): take off, fly to a point before the gap on its
// normal, choose the morphology that fits the gap's opening (control::select_morphology: the
// smallest change that clears it with margin; or fold_gap.force_morphology), fold, fly straight
// through at traverse_speed_mps, unfold on the other side, move clear of the frame and land.
// Modes: Takeoff → GapApproach → Fold → GapTraverse → Hover → Unfold → Hover → Land → Landed.
// As a leg of a longer mission (`tour`) it ends hovering at the landing spot instead (End::Hover):
// done there, for the next leg to take over.
// The gap: oracle, the configuration's (`gap.*`); camera (perception.mode=camera), what the forward
// camera measures from the approach point (msg::GapSighting: the gap detector with measure_size)
// while the vehicle settles there — the centre, normal and long axis averaged, and the size —
// with the configuration's gap only as where to look. The passage is planned through the measured
// gap (the approach point moves to its normal while the arms fold); no sightings: no passage.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/msg/gap_description.hpp"
#include "pipelines/control/morphology_selection.hpp"
#include "pipelines/mission/land_descent.hpp"
#include "pipelines/mission/mission.hpp"
#include "pipelines/mission/mode_clock.hpp"

namespace swiftlet::mission {

struct FoldGapMissionParams {
  double idle_s = 1.0;
  double takeoff_height_m = 1.0;
  double takeoff_time_s = 3.0;
  double approach_distance_m = 1.5;  // approach point before the gap's plane, along its normal
  double exit_distance_m = 1.5;      // hover point after it
  double approach_time_s = 4.0;
  double traverse_speed_mps = 1.0;   // peak speed from approach to exit point (rest-to-rest min-jerk)
  double settle_s = 1.5;             // hover before folding and after passing
  double transition_s = 3.0;         // fold and unfold
  double clear_m = 0.6;              // beyond the frame before landing (horizontal gaps)
  bool from_above = false;           // a horizontal gap: pass it downwards (a hole in a floor)
  double land_time_s = 3.0;
  int min_sightings = 10;            // camera mode: gap sightings needed at the approach point
  std::string force_morphology;      // X, H, O, T or "a1,a2,a3,a4": no selection (the baseline)
  control::MorphologySelectionParams selection;

  template <class V> void visit(V& v) {
    v.num("idle_s", idle_s, 0.0, 60.0, "time on the ground before take-off, s");
    v.num("takeoff_height_m", takeoff_height_m, 0.2, 50.0, "take-off height above the start, m");
    v.num("takeoff_time_s", takeoff_time_s, 0.5, 60.0, "take-off duration, s");
    v.num("approach_distance_m", approach_distance_m, 0.3, 50.0, "approach point's distance before the gap, m");
    v.num("exit_distance_m", exit_distance_m, 0.3, 50.0, "exit point's distance after the gap, m");
    v.num("approach_time_s", approach_time_s, 0.5, 60.0, "time to fly to the approach point, s");
    v.num("traverse_speed_mps", traverse_speed_mps, 0.1, 10.0, "peak speed through the gap (min-jerk, rest to rest), m/s");
    v.num("settle_s", settle_s, 0.0, 60.0, "hover before folding and after passing, s");
    v.num("transition_s", transition_s, 0.5, 60.0, "time allowed for the fold and the unfold, s");
    v.num("clear_m", clear_m, 0.0, 50.0, "distance kept from a horizontal gap's frame before landing, m");
    v.flag("from_above", from_above, "pass a horizontal gap downwards, from above (else from the side the vehicle starts on)");
    v.num("land_time_s", land_time_s, 0.5, 60.0, "descent time to the approach height, s");
    v.num("min_sightings", min_sightings, 1, 10000, "camera mode: gap sightings needed at the approach point");
    v.text("force_morphology", force_morphology, "fly the gap in this morphology instead of choosing (X, H, O, T or angles)");
    v.section("selection", selection);
  }
};

class FoldGapMission final : public Mission {
 public:
  enum class End { Land, Hover };  // after the gap: land, or hold (done) for the next leg
  enum class Gap { Known, Sighted };  // the configuration's gap, or the forward camera's
  // `forced`: force_morphology resolved (nullptr: choose).
  FoldGapMission(const FoldGapMissionParams& params, const msg::GapDescription& gap, const msg::VehicleDescription& vehicle,
                 const std::array<double, 4>* forced, End end = End::Land, Gap source = Gap::Known);
  // What the passage is planned through: the configuration's gap, or the measured one.
  struct GapEstimate {
    Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();
    double width_m = 0.0, height_m = 0.0;
    int sightings = 0;  // averaged (camera mode)
  };
  const GapEstimate& gap_estimate() const { return est_; }
  // Camera mode: too few sightings at the approach point, so no passage was tried.
  bool gap_unseen() const { return gap_unseen_; }
  Output step(const Inputs& in, int64_t t_ns) override;
  // The choice made at the approach point (found = false before, or if nothing fits).
  const control::MorphologyChoice& choice() const { return choice_; }
  // Where it hovers before landing (End::Hover: where it ends), and the start's height.
  const Eigen::Vector3d& landing_spot_W() const { return clear_W_; }
  double ground_z() const { return start_W_.z(); }
  double yaw() const { return yaw_; }

 private:
  void plan(const Eigen::Vector3d& start_W);
  void add_sighting(const msg::GapSighting& s);
  void give_up(int64_t t_ns);
  bool finish_sightings();

  FoldGapMissionParams params_;
  msg::GapDescription gap_;
  msg::VehicleDescription vehicle_;
  bool forced_ = false;
  End end_ = End::Land;
  Gap source_ = Gap::Known;
  GapEstimate est_;
  Eigen::Vector3d sum_center_ = Eigen::Vector3d::Zero(), sum_normal_ = Eigen::Vector3d::Zero(),
                  sum_long_ = Eigen::Vector3d::Zero();
  double sum_width_ = 0.0, sum_height_ = 0.0;
  int n_sightings_ = 0;
  bool gap_unseen_ = false;
  std::array<double, 4> forced_rad_{};
  ModeClock clock_;
  IdleGate idle_;
  LandDescent land_;
  control::MorphologyChoice choice_;
  std::array<double, 4> target_{};
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero(), approach_W_ = Eigen::Vector3d::Zero(),
                  exit_W_ = Eigen::Vector3d::Zero(), clear_W_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  int phase_ = 0;  // within Hover after the gap: 0 settle, 1 to the landing spot, 2 there (End::Hover: done)
  msg::ReferenceSegment ref_;
};

}  // namespace swiftlet::mission
