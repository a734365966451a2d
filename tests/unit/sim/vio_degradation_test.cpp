// SPDX-License-Identifier: Apache-2.0
// Landmark visibility (pinhole + walls) and the pose sensor's VIO degradation: tracking while a
// landmark is in view, inflated noise and a persisting drift without one, track loss after
// lost_after_s, the take-off pad, wall occlusion, determinism, and no change without landmarks.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/msg/time.hpp"
#include "sim/landmark_visibility.hpp"
#include "sim/pose_sensor.hpp"

namespace swiftlet::sim {
namespace {

msg::CameraDescription tilted_camera() {
  msg::CameraDescription cam;  // pampc_420g's: 752×480, f = 250 px (±43.8° vertically)
  cam.fx_px = cam.fy_px = 250.0;
  cam.tilt_down_deg = 45.0;
  return cam;
}

PlantState level(const Eigen::Vector3d& p, double yaw, int64_t t_ns) {
  PlantState s;
  s.t_ns = t_ns;
  s.p_WB = p;
  s.q_WB = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return s;
}

// A point on the optical axis 2 m from a camera at (0, 0, 1.5) + p_BC, yaw 0.
Eigen::Vector3d on_axis() {
  const double d = 2.0 / std::sqrt(2.0);
  return Eigen::Vector3d(0.05 + d, 0.0, 1.5 - d);
}

TEST(LandmarkVisibility, PinholeCentreEdgesAndBehind) {
  const auto cam = tilted_camera();
  const LandmarkWorld none;
  Eigen::Vector2d px;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  ASSERT_TRUE(landmark_in_view(cam, {0, 0, 1.5}, q, on_axis(), 0.3, none, px));
  EXPECT_LT((px - Eigen::Vector2d(376.0, 240.0)).norm(), 1e-9);
  // Left of the vehicle (+y_B) is left in the image (x_C = −y_B).
  ASSERT_TRUE(landmark_in_view(cam, {0, 0, 1.5}, q, on_axis() + Eigen::Vector3d(0, 0.3, 0), 0.3, none, px));
  EXPECT_LT(px.x(), 376.0);
  // Behind the camera, and straight ahead at the horizon (45° above the axis, outside ±43.8°).
  EXPECT_FALSE(landmark_in_view(cam, {0, 0, 1.5}, q, {-2.0, 0.0, 0.0}, 0.3, none, px));
  EXPECT_FALSE(landmark_in_view(cam, {0, 0, 1.5}, q, {10.0, 0.0, 1.5}, 0.3, none, px));
  // Pitching nose down by 30° moves a point 20° above the axis out at the top.
  const Eigen::Vector3d up20(0.05 + 3.0 * std::cos(25.0 * M_PI / 180), 0.0, 1.5 - 3.0 * std::sin(25.0 * M_PI / 180));
  ASSERT_TRUE(landmark_in_view(cam, {0, 0, 1.5}, q, up20, 0.3, none, px));
  EXPECT_LT(px.y(), 240.0);
  const Eigen::Quaterniond nose_down(Eigen::AngleAxisd(30.0 * M_PI / 180, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(landmark_in_view(cam, {0, 0, 1.5}, nose_down, on_axis(), 0.3, none, px));
  EXPECT_FALSE(landmark_in_view(cam, {0, 0, 1.5}, nose_down, up20, 0.3, none, px) && px.y() >= 0.0);
}

TEST(LandmarkVisibility, WallOccludesOnlyWhatIsBehindIt) {
  const auto cam = tilted_camera();
  LandmarkWorld world;
  world.add_landmark(on_axis());
  Eigen::Vector2d px;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_TRUE(any_landmark_in_view(cam, {0, 0, 1.5}, q, 0.3, world));
  // A 1 m wall across the line of sight, half-way; then a lower one the ray passes over.
  LandmarkWorld walled = world;
  walled.add_wall(Wall{{0.8, -1.0, 0.0}, {0.8, 1.0, 0.0}, 1.5});
  EXPECT_FALSE(any_landmark_in_view(cam, {0, 0, 1.5}, q, 0.3, walled));
  LandmarkWorld low = world;
  low.add_wall(Wall{{0.8, -1.0, 0.0}, {0.8, 1.0, 0.0}, 0.3});
  EXPECT_TRUE(landmark_in_view(cam, {0, 0, 1.5}, q, on_axis(), 0.3, low, px));
  LandmarkWorld aside = world;
  aside.add_wall(Wall{{0.8, 0.5, 0.0}, {0.8, 2.0, 0.0}, 1.5});  // beside the ray
  EXPECT_TRUE(any_landmark_in_view(cam, {0, 0, 1.5}, q, 0.3, aside));
}

// What the simulator hands the sensor: the vehicle's pose sensor and the mission's VIO degradation.
struct SensorParams {
  msg::PoseSensorSpec spec;
  VioDegradationParams vio;
};

struct Recorded {
  std::vector<msg::PoseMeasurement> z;
  PoseSensor::VioStats stats;
};

// 1 kHz for `seconds`, facing yaw(t); every delivered pose kept.
template <class Yaw>
Recorded run(const SensorParams& p, uint64_t seed, const LandmarkWorld* world, double seconds, Yaw yaw) {
  PoseSensor sensor(p.spec, p.vio, seed);
  if (world != nullptr) sensor.set_world(*world, tilted_camera());
  Recorded r;
  msg::PoseMeasurement z;
  for (int64_t k = 0; k <= static_cast<int64_t>(seconds * 1000); ++k) {
    const int64_t t = k * 1'000'000;
    sensor.observe(level({0, 0, 1.5}, yaw(ns_to_s(t)), t));
    while (sensor.pop_ready(t, z)) r.z.push_back(z);
  }
  r.stats = sensor.vio_stats();
  return r;
}

SensorParams no_pad() {
  SensorParams p;
  p.vio.takeoff_pad_ahead_m = 0.0;
  return p;
}

TEST(VioDegradation, TracksWhileALandmarkIsInView) {
  LandmarkWorld world;
  world.add_landmark(on_axis());
  const Recorded r = run(no_pad(), 3, &world, 5.0, [](double) { return 0.0; });
  EXPECT_EQ(r.stats.degraded_captures, 0u);
  EXPECT_FALSE(r.stats.track_lost);
  EXPECT_EQ(r.stats.drift_W, Eigen::Vector3d::Zero());
  EXPECT_GT(r.z.size(), 140u);
  for (const auto& z : r.z) EXPECT_EQ(z.sigma_p_m, no_pad().spec.sigma_p_m);
}

TEST(VioDegradation, WithoutLandmarksInViewNoiseGrowsThenTrackIsLost) {
  LandmarkWorld world;
  world.add_landmark({-3.0, 0.0, 0.0});  // behind
  const SensorParams p = no_pad();
  const Recorded r = run(p, 3, &world, 5.0, [](double) { return 0.0; });
  EXPECT_TRUE(r.stats.track_lost);
  EXPECT_NEAR(ns_to_s(r.stats.lost_at_ns), p.vio.lost_after_s, 1.0 / p.spec.rate_hz + 1e-9);
  // Poses only until the loss, each reporting the inflated noise plus the drift's growing spread.
  ASSERT_FALSE(r.z.empty());
  EXPECT_LT(ns_to_s(r.z.back().header.stamp_ns), p.vio.lost_after_s);
  EXPECT_NEAR(static_cast<double>(r.z.size()), p.vio.lost_after_s * p.spec.rate_hz, 1.0);
  double prev_sigma = 0.0;
  for (const auto& z : r.z) {
    EXPECT_GE(z.sigma_p_m, p.vio.degraded_noise_gain * p.spec.sigma_p_m);
    EXPECT_GE(z.sigma_p_m, prev_sigma);
    prev_sigma = z.sigma_p_m;
  }
  const double t_last = ns_to_s(r.z.back().header.stamp_ns);
  const double spread = p.vio.drift_rw_mps_per_sqrt_s * std::pow(t_last, 1.5) / std::sqrt(3.0);
  EXPECT_NEAR(prev_sigma, p.vio.degraded_noise_gain * p.spec.sigma_p_m + spread, 1e-9);
  EXPECT_GT(r.stats.dropped_captures, 100u);
  EXPECT_GT(r.stats.max_drift_m, 0.0);
}

TEST(VioDegradation, DriftAccumulatesWhileDegradedAndPersistsAfter) {
  LandmarkWorld world;
  world.add_landmark(on_axis());
  SensorParams p = no_pad();
  p.spec.sigma_p_m = 0.0;  // so each pose shows the drift itself
  p.vio.drift_rw_mps_per_sqrt_s = 0.5;
  // Look away (yaw π) from 1 s to 2 s, then back: degraded for 1 s, less than lost_after_s.
  const auto yaw = [](double t) { return t >= 1.0 && t < 2.0 ? M_PI : 0.0; };
  const Recorded r = run(p, 11, &world, 7.0, yaw);
  EXPECT_FALSE(r.stats.track_lost);
  EXPECT_NEAR(r.stats.degraded_s, 1.0, 0.05);
  const Eigen::Vector3d drift = r.stats.drift_W;
  EXPECT_GT(drift.norm(), 1e-3);
  Eigen::Vector3d at_recovery = Eigen::Vector3d::Zero();
  for (const auto& z : r.z) {
    const double t = ns_to_s(z.header.stamp_ns);
    const Eigen::Vector3d offset = z.p_WB - Eigen::Vector3d(0, 0, 1.5);
    if (t < 1.0) {
      EXPECT_EQ(offset, Eigen::Vector3d::Zero());
      EXPECT_EQ(z.sigma_p_m, 0.0);
    }
    if (t < 2.02) at_recovery = offset;
    // Back in view the drift velocity decays over recovery_tau_s: the offset settles, and stays
    // (no loop closure). The reported spread shrinks back with it.
    if (t > 2.0 + 10 * p.vio.recovery_tau_s) {
      EXPECT_LT((offset - drift).norm(), 1e-3);
      EXPECT_LT(z.sigma_p_m, 1e-3);
    }
  }
  EXPECT_GT(at_recovery.norm(), 1e-3);
  EXPECT_LT((drift - at_recovery).norm(), 0.5 * drift.norm() + 0.05);  // settles near where it was
}

TEST(VioDegradation, DriftSpreadMatchesTheVelocityRandomWalk) {
  // Velocity random walk σ for T seconds: position spread σ·T^1.5/√3 per axis.
  LandmarkWorld world;
  world.add_landmark({-3.0, 0.0, 0.0});
  SensorParams p = no_pad();
  p.vio.lost_after_s = 10.0;
  p.vio.drift_rw_mps_per_sqrt_s = 0.3;
  std::vector<double> x;
  for (uint64_t seed = 0; seed < 400; ++seed) {
    x.push_back(run(p, seed, &world, 2.0, [](double) { return 0.0; }).stats.drift_W.x());
  }
  double m = 0.0, v = 0.0;
  for (double e : x) m += e / static_cast<double>(x.size());
  for (double e : x) v += (e - m) * (e - m) / static_cast<double>(x.size() - 1);
  const double expected = 0.3 * std::pow(2.0, 1.5) / std::sqrt(3.0);
  EXPECT_NEAR(std::sqrt(v), expected, 0.12 * expected);
}

TEST(VioDegradation, TakeoffPadKeepsTheClimbTracked) {
  // Start on the ground facing +x, the only landmark far behind: the pad ahead is what the VIO
  // sees, from resting on its gear (camera 5 cm up) while it climbs straight up to 2.2 m.
  LandmarkWorld world;
  world.add_landmark({-10.0, 0.0, 0.0});
  const SensorParams p;
  world.add_landmark(takeoff_pad_W({1.0, 2.0, 0.05}, 0.0, p.vio.takeoff_pad_ahead_m));
  EXPECT_EQ(world.landmarks_W[1], Eigen::Vector3d(1.0 + p.vio.takeoff_pad_ahead_m, 2.0, 0.0));
  PoseSensor sensor(p.spec, p.vio, 1);
  sensor.set_world(world, tilted_camera());
  for (int64_t k = 0; k <= 3000; ++k) {
    const double z = 0.05 + 2.15 * std::min(1.0, static_cast<double>(k) / 3000.0);
    sensor.observe(level({1.0, 2.0, z}, 0.0, k * 1'000'000));
  }
  EXPECT_GT(sensor.vio_stats().captures, 80u);
  EXPECT_EQ(sensor.vio_stats().degraded_captures, 0u);
}

TEST(VioDegradation, SameSeedSameOutputs) {
  LandmarkWorld world;
  world.add_landmark(on_axis());
  const auto yaw = [](double t) { return t > 0.5 ? 1.5 * t : 0.0; };  // turns away and back
  const Recorded a = run(no_pad(), 5, &world, 6.0, yaw), b = run(no_pad(), 5, &world, 6.0, yaw),
            c = run(no_pad(), 6, &world, 6.0, yaw);
  ASSERT_EQ(a.z.size(), b.z.size());
  for (size_t i = 0; i < a.z.size(); ++i) EXPECT_EQ(a.z[i].p_WB, b.z[i].p_WB);
  EXPECT_EQ(a.stats.drift_W, b.stats.drift_W);
  EXPECT_GT(a.stats.degraded_captures, 0u);
  EXPECT_NE(a.stats.drift_W, c.stats.drift_W);
}

TEST(VioDegradation, NoLandmarksNoChange) {
  // Without landmarks (hover, gap) the sensor draws exactly what it did before: an empty world
  // or none gives the same poses, never degraded, whatever the camera sees.
  const LandmarkWorld empty;
  const auto yaw = [](double t) { return t; };
  const Recorded a = run(SensorParams{}, 9, nullptr, 3.0, yaw), b = run(SensorParams{}, 9, &empty, 3.0, yaw);
  ASSERT_EQ(a.z.size(), b.z.size());
  for (size_t i = 0; i < a.z.size(); ++i) {
    EXPECT_EQ(a.z[i].p_WB, b.z[i].p_WB);
    EXPECT_EQ(a.z[i].sigma_p_m, SensorParams{}.spec.sigma_p_m);
  }
  EXPECT_EQ(b.stats.captures, 0u);
}

}  // namespace
}  // namespace swiftlet::sim
