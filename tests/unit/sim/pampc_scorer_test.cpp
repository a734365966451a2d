// SPDX-License-Identifier: Apache-2.0
// PampcScorerTask on in-memory channels: only Track is scored; the point of interest's visibility
// and pixel error from the true camera, pitch and climb above the reference, VIO blindness, the
// end of the run on done, and failure when the vehicle is far off its reference.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "sim/scorers/pampc_scorer_task.hpp"

namespace swiftlet::sim {
namespace {

struct Rig {
  Channel<msg::StateEstimate> truth{"truth", 2048};
  Channel<msg::ReferenceSegment> ref{"ref", 64};
  Channel<msg::MissionStatus> status{"status", 64};
  std::atomic<bool> stop{false};
  PampcScorerTask::Setup setup;
  Rig() {
    setup.camera.fx_px = setup.camera.fy_px = 250.0;
    setup.camera.tilt_down_deg = 45.0;
    setup.time_limit_ns = 100'000'000'000;
  }
};

// A point on the optical axis of a level vehicle at (0, 0, 1.5) facing +x, 2 m from the camera.
const Eigen::Vector3d kOnAxis(0.05 + std::sqrt(2.0), 0.0, 1.5 - std::sqrt(2.0));

msg::ReferenceSegment hold(const Eigen::Vector3d& p, int64_t t_ns) {
  msg::ReferenceSegment seg;
  seg.t0_ns = t_ns;
  seg.coeffs.col(0) = p;
  seg.armed = true;
  seg.poi_W = kOnAxis;
  seg.has_poi = true;
  return seg;
}

// One second of truth at 1 kHz with the given pose, status `mode`, scorer stepped at 100 Hz.
void fly(Rig& r, PampcScorerTask& scorer, int64_t& t, msg::MissionMode mode, const Eigen::Vector3d& p,
         const Eigen::Quaterniond& q, bool done = false) {
  msg::MissionStatus st;
  st.header.stamp_ns = t;
  st.mode = mode;
  st.done = done;
  r.status.push(st);
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < 10; ++i, t += 1'000'000) {
      msg::StateEstimate x;
      x.header.stamp_ns = t;
      x.p_WB = p;
      x.q_WB = q;
      x.valid = true;
      r.truth.push(x);
    }
    scorer.step(Tick{t, 10'000'000, 0});
  }
}

TEST(PampcScorerTask, ScoresVisibilityPitchAndClimbInTrackOnly) {
  Rig r;
  r.setup.world.add_landmark(kOnAxis);
  PampcScorerTask scorer(PampcScorerTask::Inputs{r.truth, r.ref, r.status}, r.setup, nullptr, nullptr, r.stop);
  int64_t t = 0;
  const Eigen::Vector3d p(0, 0, 1.5);
  r.ref.push(hold(p, 0));
  // Hover (not scored) pitched away, then 1 s of Track centred, then 1 s of Track pitched 55° nose
  // down and 0.25 m above the reference, which pushes the point out of the 44° half-height image.
  fly(r, scorer, t, msg::MissionMode::Hover, p, Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY())));
  fly(r, scorer, t, msg::MissionMode::Track, p, Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond nose_down(Eigen::AngleAxisd(55.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  fly(r, scorer, t, msg::MissionMode::Track, p + Eigen::Vector3d(0, 0, 0.25), nose_down);
  EXPECT_FALSE(r.stop.load());
  const auto m = scorer.metrics();
  EXPECT_NEAR(m["scored_s"].get<double>(), 2.0, 0.011);
  EXPECT_NEAR(m["poi_visible_frac"].get<double>(), 0.5, 0.01);
  EXPECT_LT(m["poi_center_err_px_rms"].get<double>(), 1e-6);  // visible only while centred
  EXPECT_NEAR(m["max_pitch_deg"].get<double>(), 55.0, 1e-9);
  EXPECT_NEAR(m["max_climb_m"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(m["pos_err_rms_m"].get<double>(), 0.25 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(m["vio_degraded_frac"].get<double>(), 0.5, 0.01);  // the only landmark is the POI
  EXPECT_FALSE(m["vio_track_lost"].get<bool>());
  EXPECT_TRUE(m["solve_us_p50"].is_null());  // no MPC
  EXPECT_FALSE(scorer.success());            // not done yet

  fly(r, scorer, t, msg::MissionMode::Hover, p, Eigen::Quaterniond::Identity(), true);
  EXPECT_TRUE(r.stop.load());
  EXPECT_TRUE(scorer.success()) << scorer.failure_reason();
}

TEST(PampcScorerTask, FarOffTheReferenceIsAFailureAndEndsTheRun) {
  Rig r;
  PampcScorerTask scorer(PampcScorerTask::Inputs{r.truth, r.ref, r.status}, r.setup, nullptr, nullptr, r.stop);
  int64_t t = 0;
  r.ref.push(hold({0, 0, 1.5}, 0));
  fly(r, scorer, t, msg::MissionMode::Track, {5.0, 0.0, 1.5}, Eigen::Quaterniond::Identity(), true);
  EXPECT_TRUE(r.stop.load());
  EXPECT_FALSE(scorer.success());
  EXPECT_NE(scorer.failure_reason().find("off the reference"), std::string::npos);
}

TEST(PampcScorerTask, UpsideDownIsACrash) {
  Rig r;
  PampcScorerTask scorer(PampcScorerTask::Inputs{r.truth, r.ref, r.status}, r.setup, nullptr, nullptr, r.stop);
  int64_t t = 0;
  r.ref.push(hold({0, 0, 1.5}, 0));
  const Eigen::Quaterniond upside_down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  fly(r, scorer, t, msg::MissionMode::Hover, {0, 0, 1.5}, upside_down);
  EXPECT_TRUE(r.stop.load());
  EXPECT_TRUE(scorer.metrics()["crashed"].get<bool>());
  EXPECT_FALSE(scorer.success());
}

}  // namespace
}  // namespace swiftlet::sim
