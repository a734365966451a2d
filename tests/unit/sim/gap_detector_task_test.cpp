// SPDX-License-Identifier: Apache-2.0
// gap_detector task: a rendered fisheye frame through the frame pool comes out as the body pose
// in W (T_WB = T_WG T_CG^-1 T_BC^-1) at the frame's capture time, with the range-scaled noise,
// on every output; a frame without the gap publishes nothing. After its first frame the task
// takes everything a frame allocates from its frame arena, and without the arena the heap.
#include "tasks/gap_detector_task.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "../perception/gap_scene.hpp"
#include "core/heap.hpp"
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
  GapDetectorTask task(detector, params, cam, gap, frames, {&a, &b}, 16.0);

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

#if SWIFTLET_MALLOC_HOOK
// Heap allocations of the task's steps on frames 2..6 of the gap seen from nearby.
uint64_t heap_allocations_after_first_frame(double arena_mb, heap::Arena::Stats& arena) {
  const msg::CameraDescription cam = pt::gap_camera();
  const msg::GapDescription gap = pt::gap_at(30.0, 0.0);
  const sim::Scene scene = pt::gap_scene(gap);
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 5);
  FramePool frames(cam.width_px, cam.height_px);
  perception::GapDetector detector(perception::GapDetectorParams{}, cam, gap);
  Channel<msg::PoseMeasurement> out("out", 16);
  GapDetectorTask task(detector, perception::GapPoseParams{}, cam, gap, frames, {&out}, arena_mb);
  uint64_t allocations = 0;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Isometry3d T_WC = pt::camera_pose(gap, cam, 2.0 + 0.1 * i, Eigen::Vector2d(0.2, -0.1), 8.0);
    const int64_t t_ns = (i + 1) * 33'000'000;
    EXPECT_TRUE(sim::render_into(frames, renderer, scene, T_WC, static_cast<uint32_t>(i), t_ns, 7));
    const uint64_t before = heap::thread_allocations();
    task.step(Tick{t_ns + 1'000'000, 33'000'000, static_cast<uint64_t>(i)});
    if (i > 0) allocations += heap::thread_allocations() - before;
    msg::PoseMeasurement z;
    EXPECT_TRUE(out.pop(z)) << "frame " << i;
  }
  if (task.arena() != nullptr) arena = task.arena()->stats();
  return allocations;
}

TEST(GapDetectorTask, FramesAfterTheFirstAllocateNothingOnTheHeap) {
  heap::Arena::Stats with{}, without{};
  EXPECT_EQ(heap_allocations_after_first_frame(16.0, with), 0u);
  EXPECT_EQ(with.overflows, 0u);
  EXPECT_EQ(with.held_blocks, 0u) << "a frame left blocks in the arena";
  EXPECT_GT(with.allocations, 100u);  // OpenCV's contours, PnP
  // The baseline: the same frames on the heap.
  EXPECT_GT(heap_allocations_after_first_frame(0.0, without), 100u);
}
#endif

}  // namespace
}  // namespace swiftlet::tasks
