// SPDX-License-Identifier: Apache-2.0
// gap_detector task: a rendered fisheye frame through the frame pool comes out as the body pose
// in W (T_WB = T_WG T_CG^-1 T_BC^-1) at the frame's capture time, with the range-scaled noise,
// on every output; a frame without the gap publishes nothing.
#include "tasks/gap_detector_task.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "../perception/gap_scene.hpp"
#include "sim/camera_frames.hpp"

namespace swiftlet::tasks {
namespace {

namespace pt = perception::testing;

TEST(GapDetectorTask, PublishesTheBodyPoseInWAtCaptureTime) {
  const msg::CameraDescription cam = pt::gap_camera();
  const msg::GapDescription gap = pt::gap_at(30.0, 0.0);
  const sim::Scene scene = pt::gap_scene(gap);
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 5);
  FramePool frames(cam.width_px, cam.height_px);
  perception::GapDetector detector(perception::GapDetectorParams{}, cam, gap);
  Channel<msg::PoseMeasurement> a("a", 4), b("b", 4);
  perception::GapPoseParams params;
  GapDetectorTask task(detector, params, cam, gap, frames, {&a, &b});

  // A body 2 m in front of the gap, yawed and rolled a little.
  const Eigen::Isometry3d T_WC0 = pt::camera_pose(gap, cam, 2.0, Eigen::Vector2d(0.2, -0.1), 8.0);
  Eigen::Isometry3d T_WB = T_WC0 * cam.T_BC().inverse();
  T_WB.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d T_WC = sim::CameraRenderer::T_WC(T_WB, cam);
  ASSERT_TRUE(sim::render_into(frames, renderer, scene, T_WC, 0, 123'000'000, 7));
  ASSERT_TRUE(task.has_input());
  task.step(Tick{124'000'000, 0, 0});
  msg::PoseMeasurement z, z2;
  ASSERT_TRUE(a.pop(z));
  ASSERT_TRUE(b.pop(z2));
  EXPECT_EQ(z.header.stamp_ns, 123'000'000);
  EXPECT_LT((z.p_WB - T_WB.translation()).norm(), 0.02);
  EXPECT_LT(z.q_WB.angularDistance(Eigen::Quaterniond(T_WB.linear())), 0.02);
  const double range = (T_WC.inverse() * gap.center_W).norm();
  EXPECT_NEAR(z.sigma_p_m, params.sigma_p_min_m + params.sigma_p_per_m * range, 0.01);
  EXPECT_EQ(z2.p_WB, z.p_WB);
  EXPECT_EQ(task.stats().detections, 1u);

  // Looking away from the gap: a frame, no pose.
  Eigen::Isometry3d away = T_WB;
  away.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  ASSERT_TRUE(sim::render_into(frames, renderer, scene, sim::CameraRenderer::T_WC(away, cam), 1, 160'000'000, 8));
  task.step(Tick{161'000'000, 37'000'000, 1});
  EXPECT_FALSE(a.pop(z));
  EXPECT_EQ(task.stats().frames, 2u);
  EXPECT_EQ(task.stats().detections, 1u);
}

}  // namespace
}  // namespace swiftlet::tasks
