// SPDX-License-Identifier: Apache-2.0
// The landing state machine (F.2.6) with an ideal vehicle (it flies its reference exactly), a
// platform on a line or circle, and a down camera that sees the pad within its footprint (20 Hz,
// 5 cm noise): it explores, tracks, descends and stops the motors on the rangefinder, landing
// on the pad — also through a forced 2 s detection gap during tracking.
#include "pipelines/mission/landing_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::mission {
namespace {

constexpr int64_t kMs = 1'000'000;

struct Pad {
  Eigen::Vector3d p;
  Eigen::Vector3d v;
};

struct Outcome {
  std::vector<msg::MissionMode> modes;
  bool landed = false;
  double touchdown_err_m = 1e9;
  double time_s = 0.0;
};

template <class PadAt>
Outcome fly(const PadAt& pad_at, double gap_from_s, double gap_s) {
  LandingMissionParams p;
  LandingMission m(p);
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = Eigen::Vector3d(0, 0, 0.05);
  x.q_WB = Eigen::Quaterniond::Identity();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 0.05);
  Outcome out;
  out.modes.push_back(msg::MissionMode::Idle);
  double track_since = -1.0;
  std::vector<msg::TargetDetection> detections;
  for (int64_t t = 0; t < 90'000 * kMs; t += 20 * kMs) {
    const double ts = ns_to_s(t);
    const Pad pad = pad_at(ts);
    const double h = x.p_WB.z() - pad.p.z();
    const double footprint = 0.8 * std::max(x.p_WB.z(), 0.1);  // ~77° field of view, down
    const bool in_gap = track_since >= 0 && ts > track_since + gap_from_s && ts < track_since + gap_from_s + gap_s;
    if (t % (50 * kMs) == 0 && (x.p_WB.head<2>() - pad.p.head<2>()).norm() < footprint && h > 0.5 && !in_gap) {
      msg::TargetDetection d;
      d.header.stamp_ns = t;
      d.p_W = pad.p + Eigen::Vector3d(n(rng), n(rng), n(rng));
      detections.push_back(d);
    }
    msg::RangeSample r;
    r.header.stamp_ns = t;
    r.valid = true;
    r.range_m = (x.p_WB.head<2>() - pad.p.head<2>()).cwiseAbs().maxCoeff() < 0.75 ? h : x.p_WB.z();
    const Mission::Output o = m.step({.estimate = x, .detections = detections, .ranges = {&r, 1}}, t);
    detections.clear();
    if (o.mode != out.modes.back()) out.modes.push_back(o.mode);
    if (o.mode == msg::MissionMode::Track && track_since < 0) track_since = ts;
    if (o.done) {
      out.landed = true;
      out.touchdown_err_m = (x.p_WB.head<2>() - pad.p.head<2>()).norm();
      out.time_s = ts;
      break;
    }
    const msg::ReferenceState ref = msg::sample(o.reference, t + 20 * kMs);
    x.p_WB = ref.p_W;
    x.v_WB = ref.v_W;
  }
  return out;
}

Pad line_pad(double t) { return {Eigen::Vector3d(-8.0 + 1.2 * t, 3.0, 0.4), Eigen::Vector3d(1.2, 0, 0)}; }
Pad circle_pad(double t) {
  const double r = 6.0, w = 2.5 / r;
  return {Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.4),
          Eigen::Vector3d(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0)};
}

TEST(LandingMission, LawnmowerCoversTheArea) {
  std::vector<Eigen::Vector3d> wps;
  lawnmower_waypoints({-10, -10, 0}, {10, 10, 0}, 4.0, 5.0, wps);
  ASSERT_EQ(wps.size(), 10u);
  EXPECT_EQ(wps[0], Eigen::Vector3d(-10, -10, 4));
  EXPECT_EQ(wps[1], Eigen::Vector3d(10, -10, 4));
  EXPECT_EQ(wps[2], Eigen::Vector3d(10, -5, 4));
  EXPECT_EQ(wps.back(), Eigen::Vector3d(10, 10, 4));  // 5 rows: the last runs forward again
}

TEST(LandingMission, ExploresTracksAndLandsOnAMovingPad) {
  for (const auto& [name, o] : {std::pair{"line", fly(line_pad, 1e9, 0.0)}, std::pair{"circle", fly(circle_pad, 1e9, 0.0)}}) {
    std::string seq;
    for (auto md : o.modes) seq += std::string(msg::to_string(md)) + " ";
    ASSERT_TRUE(o.landed) << name << ": " << seq;
    EXPECT_LT(o.touchdown_err_m, 0.25) << name;
    ASSERT_GE(o.modes.size(), 5u) << name;
    EXPECT_EQ(o.modes.back(), msg::MissionMode::Landed) << name;
    EXPECT_EQ(o.modes[o.modes.size() - 2], msg::MissionMode::Land) << name;
    RecordProperty(std::string(name) + "_touchdown_err_m", std::to_string(o.touchdown_err_m));
  }
}

TEST(LandingMission, LandsThroughATwoSecondDetectionGapWhileTracking) {
  const Outcome o = fly(circle_pad, 0.5, 2.0);
  ASSERT_TRUE(o.landed);
  EXPECT_LT(o.touchdown_err_m, 0.25);
}

}  // namespace
}  // namespace swiftlet::mission
