// SPDX-License-Identifier: Apache-2.0
// Tag PnP (F.2.2): exact on noiseless corners (pinhole and fisheye), within 1 cm / 1° at 2 m with
// 0.3 px corner noise and on rendered images through the real detector, and the platform position
// in W from the vehicle pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "pipelines/perception/tag_pose.hpp"
#include "tag_scene.hpp"

namespace swiftlet::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Corners as the detector reports them: camera-model pixels shifted into libapriltag's convention.
std::array<Eigen::Vector2d, 4> detector_corners(double size_m, const msg::CameraDescription& camera,
                                                const Eigen::Matrix3d& R_CT, const Eigen::Vector3d& p_C) {
  auto px = testing::true_corners(size_m, camera, R_CT, p_C);
  for (auto& c : px) c -= Eigen::Vector2d::Constant(kAprilTagToCameraPx);
  return px;
}

// Random views of the tag: 1..6 m, tilted up to 50° about a random in-plane axis, any yaw, the
// centre anywhere in the middle of the image.
testing::TagView random_view(const msg::CameraDescription& camera, std::mt19937& rng, double distance_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double phi = std::numbers::pi * u(rng);
  const Eigen::Vector3d axis(std::cos(phi), std::sin(phi), 0.0);
  testing::TagView v = testing::tag_view(camera, distance_m, 0.0, std::numbers::pi * u(rng),
                                         Eigen::Vector2d(150.0 * u(rng), 100.0 * u(rng)));
  v.R_CT = v.R_CT * Eigen::AngleAxisd(50.0 * kDeg * 0.5 * (1.0 + u(rng)), axis).toRotationMatrix();
  return v;
}

void expect_exact(const msg::CameraDescription& camera, bool refine) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dist(1.0, 6.0);
  TagPoseParams params;
  params.refine = refine;
  for (int trial = 0; trial < 200; ++trial) {
    const testing::TagView v = random_view(camera, rng, dist(rng));
    const TagPose pose = estimate_tag_pose(detector_corners(1.2, camera, v.R_CT, v.p_C), 1.2, camera, params);
    ASSERT_TRUE(pose.ok) << trial;
    EXPECT_LT((pose.p_C - v.p_C).norm(), 1e-6) << trial;
    EXPECT_LT(angle_between(pose.R_CT, v.R_CT), 1e-6) << trial;
    EXPECT_LT(pose.reprojection_error_px, 1e-6) << trial;
  }
}

TEST(TagPose, ExactOnNoiselessCornersPinhole) {
  msg::CameraDescription camera;
  expect_exact(camera, false);
  expect_exact(camera, true);
}

TEST(TagPose, ExactOnNoiselessCornersFisheye) {
  msg::CameraDescription camera;
  camera.model = msg::CameraDescription::Model::Equidistant;
  camera.fx_px = camera.fy_px = 180.0;
  expect_exact(camera, true);
}

TEST(TagPose, WithinACentimetreAndADegreeAt2mWithCornerNoise) {
  msg::CameraDescription camera;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  const TagPoseParams params;
  double worst_p = 0.0, worst_R = 0.0, sum_p2 = 0.0;
  std::vector<double> errs_R;
  constexpr int kTrials = 500;
  for (int trial = 0; trial < kTrials; ++trial) {
    const testing::TagView v = random_view(camera, rng, 2.0);
    auto corners = detector_corners(params.tag_size_m, camera, v.R_CT, v.p_C);
    for (auto& c : corners) c += Eigen::Vector2d(noise(rng), noise(rng));
    const TagPose pose = estimate_tag_pose(corners, params.tag_size_m, camera, params);
    ASSERT_TRUE(pose.ok) << trial;
    const double e_p = (pose.p_C - v.p_C).norm();
    worst_p = std::max(worst_p, e_p);
    sum_p2 += e_p * e_p;
    worst_R = std::max(worst_R, angle_between(pose.R_CT, v.R_CT));
    errs_R.push_back(angle_between(pose.R_CT, v.R_CT) / kDeg);
  }
  std::sort(errs_R.begin(), errs_R.end());
  std::printf("0.3 px noise at 2 m, %d views: position RMS %.2f mm, worst %.2f mm; rotation p50 %.3f, p99 %.3f, "
              "worst %.3f deg\n",
              kTrials, 1e3 * std::sqrt(sum_p2 / kTrials), 1e3 * worst_p, errs_R[kTrials / 2], errs_R[kTrials * 99 / 100],
              worst_R / kDeg);
  EXPECT_LT(worst_p, 0.01);
  EXPECT_LT(worst_R, 1.0 * kDeg);
}

// Rendered tag -> the real detector (flight defaults) -> PnP: corner order, pixel convention and
// tag size semantics all have to agree for this to hold.
TEST(TagPose, RenderedTagThroughTheDetectorAt2m) {
  msg::CameraDescription camera;
  TagDetector detector;
  const TagPoseParams params;
  std::mt19937 rng(3);
  double worst_p = 0.0, worst_R = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const testing::TagView v = random_view(camera, rng, 2.0);
    cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(150));
    testing::draw_tag(image, TagFamily::Tag36h11, 0, params.tag_size_m, camera, v.R_CT, v.p_C);
    std::array<TagDetection, 4> found;
    ASSERT_EQ(detector.detect(testing::view_of(image), found).count, 1) << trial;
    const TagPose pose = estimate_tag_pose(found[0], camera, params);
    ASSERT_TRUE(pose.ok) << trial;
    worst_p = std::max(worst_p, (pose.p_C - v.p_C).norm());
    worst_R = std::max(worst_R, angle_between(pose.R_CT, v.R_CT));
  }
  std::printf("rendered at 2 m, flight defaults: worst position %.2f mm, worst rotation %.3f deg\n", 1e3 * worst_p,
              worst_R / kDeg);
  EXPECT_LT(worst_p, 0.01);
  EXPECT_LT(worst_R, 1.0 * kDeg);
}

// kAprilTagToCameraPx: at full resolution the library's corners sit half a pixel right of and
// below the true ones in OpenCV's (and CameraDescription's) convention.
TEST(TagPose, LibraryPixelOffsetIsHalfAPixel) {
  msg::CameraDescription camera;
  TagDetectorParams dp;
  dp.decimate = 1.0;
  dp.refine_edges = false;
  TagDetector detector(dp);
  std::mt19937 rng(5);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int n = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const testing::TagView v = random_view(camera, rng, 2.5);
    cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(150));
    testing::draw_tag(image, TagFamily::Tag36h11, 2, 1.2, camera, v.R_CT, v.p_C);
    std::array<TagDetection, 4> found;
    ASSERT_EQ(detector.detect(testing::view_of(image), found).count, 1) << trial;
    const auto truth = testing::true_corners(1.2, camera, v.R_CT, v.p_C);
    for (size_t k = 0; k < 4; ++k, ++n) mean += found[0].corners_px[k] - truth[k];
  }
  mean /= n;
  EXPECT_NEAR(mean.x(), -kAprilTagToCameraPx, 0.1);
  EXPECT_NEAR(mean.y(), -kAprilTagToCameraPx, 0.1);
}

// (F.2.2) with a down-looking camera on a tilted, yawed vehicle over a pad lying face up.
TEST(TagPose, PlatformPositionInWorld) {
  msg::CameraDescription camera;
  camera.tilt_down_deg = 90.0;
  camera.p_BC_m = Eigen::Vector3d(0.05, 0.01, -0.03);
  const Eigen::Vector3d p_WB(3.0, -2.0, 4.0);
  const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d p_WT(3.4, -1.5, 0.3);
  const Eigen::Matrix3d R_WT = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  const Eigen::Matrix3d R_WB = q_WB.toRotationMatrix(), R_BC = camera.R_BC();
  const Eigen::Matrix3d R_CT = R_BC.transpose() * R_WB.transpose() * R_WT;
  const Eigen::Vector3d p_C = R_BC.transpose() * (R_WB.transpose() * (p_WT - p_WB) - camera.p_BC_m);
  const TagPoseParams params;
  for (const auto& c : tag_corners_T(params.tag_size_m)) {
    Eigen::Vector2d px;
    ASSERT_TRUE(camera.project(R_CT * c + p_C, 0.1, px)) << "pad corner out of view";
  }
  const TagPose pose = estimate_tag_pose(detector_corners(params.tag_size_m, camera, R_CT, p_C), params.tag_size_m,
                                         camera, params);
  ASSERT_TRUE(pose.ok);
  const TagInWorld w = tag_in_world(p_WB, q_WB, camera, pose);
  EXPECT_LT((w.p_W - p_WT).norm(), 1e-6);
  EXPECT_LT(angle_between(w.R_WT, R_WT), 1e-6);
  EXPECT_GT(w.R_WT(2, 2), 0.999);  // z_T up: the face looks at the sky
}

TEST(TagPose, NestedTagHasItsOwnSize) {
  TagPoseParams params;
  params.nested_tag_id = 42;
  EXPECT_EQ(params.size_of(0), params.tag_size_m);
  EXPECT_EQ(params.size_of(42), params.nested_tag_size_m);
  msg::CameraDescription camera;
  const testing::TagView v = testing::tag_view(camera, 0.6, 0.2, 0.4);
  TagDetection d;
  d.id = 42;
  d.corners_px = detector_corners(params.nested_tag_size_m, camera, v.R_CT, v.p_C);
  const TagPose pose = estimate_tag_pose(d, camera, params);
  ASSERT_TRUE(pose.ok);
  EXPECT_LT((pose.p_C - v.p_C).norm(), 1e-6);
}

TEST(TagPose, DegenerateCornersAreNotOk) {
  msg::CameraDescription camera;
  const TagPoseParams params;
  std::array<Eigen::Vector2d, 4> same;
  same.fill(Eigen::Vector2d(300.0, 200.0));
  EXPECT_FALSE(estimate_tag_pose(same, 1.2, camera, params).ok);
  std::array<Eigen::Vector2d, 4> line{Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 100), Eigen::Vector2d(300, 100),
                                      Eigen::Vector2d(400, 100)};
  EXPECT_FALSE(estimate_tag_pose(line, 1.2, camera, params).ok);
  std::array<Eigen::Vector2d, 4> nan = line;
  nan[2].x() = std::nan("");
  EXPECT_FALSE(estimate_tag_pose(nan, 1.2, camera, params).ok);
  // Clockwise corners fit only the back of the tag.
  const testing::TagView v = testing::tag_view(camera, 2.0, 0.0, 0.0);
  auto mirrored = detector_corners(1.2, camera, v.R_CT, v.p_C);
  std::swap(mirrored[1], mirrored[3]);
  EXPECT_FALSE(estimate_tag_pose(mirrored, 1.2, camera, params).ok);
}

}  // namespace
}  // namespace swiftlet::perception
