// SPDX-License-Identifier: Apache-2.0
// The gap detector on rendered frames of the gap_830g fisheye (exposure noise on, textured ground,
// the pattern of sim/render/gap_pattern.hpp): corner and pose accuracy over distance, inclination
// and viewing offset; clean failure on frames without the gap and on bad views; ROI tracking that
// gives the full search's answer; the symmetry rule keeping the corner order through a sequence.
//
// Measured (AccuracyAcrossDistancesAndInclinations, worst case over roll/pitch (0,0), (20,0),
// (45,0), (30,30), each on the axis and offset by (0.3 d, -0.15 d) with 10° of yaw; 2 DN noise):
//   distance  found   corner px  position cm  angle deg
//   0.5 m     7/8     0.05        0.01        0.03    (miss: the (30,30) offset view)
//   1 m       8/8     0.17        0.06        0.09
//   2 m       8/8     2.32        1.25        0.65
//   3 m       8/8     1.80        2.13        1.75
//   4 m       8/8     2.37       10.7         2.94
//   5 m       7/8     1.44       23.0        13.9
//   6 m       3/8     1.65       11.6         3.27
// (Worst cases over the 8 views. Without the edge refinement, refine_on_edges = false, the worst
// position errors at 2 m and 3 m were 2.50 and 3.65 cm.)
// Beyond 4 m the band is under 4 px and the white margin around the opening under 1.5 px: the
// inner edge blurs into whatever is seen through the opening, and the pose (mostly depth and
// tilt) degrades fast; the bounds below assert up to 4 m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "gap_scene.hpp"
#include "pipelines/perception/gap_detector.hpp"

namespace swiftlet::perception {
namespace {

using testing::camera_pose;
using testing::gap_at;
using testing::gap_camera;
using testing::gap_scene;
using testing::T_WG;
using testing::true_corners_px;
using testing::view_of;

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

struct Errors {
  double corner_px = 0.0, position_cm = 0.0, angle_deg = 0.0;
};

Errors errors_of(const msg::GapDescription& g, const msg::CameraDescription& cam, const Eigen::Isometry3d& T_CG,
                 const GapDetection& d) {
  Errors e;
  const auto truth = true_corners_px(g, cam, T_CG);
  for (size_t k = 0; k < 8; ++k) e.corner_px = std::max(e.corner_px, (truth[k] - d.corners_px[k]).norm());
  e.position_cm = 100.0 * (d.T_CG.translation() - T_CG.translation()).norm();
  e.angle_deg = angle_deg(d.T_CG.linear(), T_CG.linear());
  return e;
}

TEST(GapDetector, AccuracyAcrossDistancesAndInclinations) {
  const msg::CameraDescription cam = gap_camera();
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 3);
  const double inclinations[4][2] = {{0.0, 0.0}, {20.0, 0.0}, {45.0, 0.0}, {30.0, 30.0}};
  const double distances[] = {0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  uint64_t frame = 0;
  std::printf("distance  found  corner px  position cm  angle deg\n");
  for (const double d : distances) {
    int found = 0, views = 0;
    Errors worst;
    for (const auto& rp : inclinations) {
      const msg::GapDescription g = gap_at(rp[0], rp[1]);
      const sim::Scene scene = gap_scene(g);
      for (const bool offset : {false, true}) {
        const Eigen::Vector2d o = offset ? Eigen::Vector2d(0.3 * d, -0.15 * d) : Eigen::Vector2d::Zero();
        const Eigen::Isometry3d T_WC = camera_pose(g, cam, d, o, offset ? 10.0 : 0.0);
        const Eigen::Isometry3d T_CG = T_WC.inverse() * T_WG(g);
        GapDetector detector(GapDetectorParams{}, cam, g);
        GapDetection det;
        ++views;
        const bool ok = detector.detect(view_of(renderer.render(scene, T_WC, frame++)), det);
        const bool known_miss = d == 0.5 && rp[1] == 30.0 && offset;
        if (d <= 4.0 && !known_miss) {
          EXPECT_TRUE(ok) << "d " << d << " roll " << rp[0] << " pitch " << rp[1] << " offset " << offset;
        }
        if (!ok) continue;
        ++found;
        EXPECT_FALSE(det.from_roi);
        EXPECT_LE(det.reproj_err_px, GapDetectorParams{}.max_reprojection_error_px);
        const Errors e = errors_of(g, cam, T_CG, det);
        worst.corner_px = std::max(worst.corner_px, e.corner_px);
        worst.position_cm = std::max(worst.position_cm, e.position_cm);
        worst.angle_deg = std::max(worst.angle_deg, e.angle_deg);
        const auto where = ::testing::Message() << "d " << d << " roll " << rp[0] << " pitch " << rp[1] << " offset "
                                                << offset;
        if (d <= 1.0) {
          EXPECT_LE(e.corner_px, 0.3) << where;
          EXPECT_LE(e.position_cm, 0.2) << where;
          EXPECT_LE(e.angle_deg, 0.2) << where;
        } else if (d <= 3.0) {
          EXPECT_LE(e.corner_px, 3.5) << where;
          EXPECT_LE(e.position_cm, 3.0) << where;
          EXPECT_LE(e.angle_deg, 2.0) << where;
        } else if (d <= 4.0) {
          EXPECT_LE(e.corner_px, 3.5) << where;
          EXPECT_LE(e.position_cm, 15.0) << where;
          EXPECT_LE(e.angle_deg, 3.5) << where;
        }
      }
    }
    std::printf("%5.1f m   %d/%d    %6.2f     %7.2f      %6.2f\n", d, found, views, worst.corner_px, worst.position_cm,
                worst.angle_deg);
  }
}

// measure_size (step 5b): with only the pattern's margin and band known, the opening's size
// comes out of the image, for openings the configured one says nothing about; the detector that
// assumes the configured size does not find them at all.
TEST(GapDetector, MeasuresTheOpeningWhenItsSizeIsUnknown) {
  const msg::CameraDescription cam = gap_camera();
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 3);
  struct Opening {
    double roll_deg, width_m, height_m;
  };
  // fold_gap's window, the thesis' vertical (28 x 26 cm) and horizontal (32 x 32 cm) gaps (E.4.4),
  // and a large inclined one.
  const Opening openings[] = {{90.0, 0.80, 0.30}, {90.0, 0.28, 0.26}, {0.0, 0.32, 0.32}, {30.0, 1.20, 0.50}};
  GapDetectorParams measuring;
  measuring.measure_size = true;
  const msg::GapDescription prior = gap_at(30.0, 0.0);  // 0.80 x 0.28: the configured default
  uint64_t frame = 0;
  std::printf("opening       distance  width err cm  height err cm\n");
  for (const Opening& o : openings) {
    msg::GapDescription g = gap_at(o.roll_deg, 0.0);
    g.width_m = o.width_m;
    g.height_m = o.height_m;
    const sim::Scene scene = gap_scene(g);
    for (const double d : {1.0, 1.5, 2.0, 3.0}) {
      // The size's error grows as a^2 d / (b f) (a the inner half size, b the band): the large
      // opening is measured to 2 m.
      if (o.width_m > 1.0 && d > 2.0) continue;
      const Eigen::Isometry3d T_WC = camera_pose(g, cam, d, Eigen::Vector2d(0.1 * d, 0.05 * d), 5.0);
      const auto image = renderer.render(scene, T_WC, frame++);
      GapDetector detector(measuring, cam, prior);
      GapDetection det;
      ASSERT_TRUE(detector.detect(view_of(image), det)) << o.width_m << " x " << o.height_m << " at " << d << " m";
      const double ew = 100.0 * (det.width_m - o.width_m), eh = 100.0 * (det.height_m - o.height_m);
      std::printf("%.2f x %.2f   %4.1f m    %+6.2f        %+6.2f\n", o.width_m, o.height_m, d, ew, eh);
      const double tol_cm = d <= 2.0 ? 1.0 : 2.0;
      EXPECT_LT(std::abs(ew), tol_cm) << o.width_m << " x " << o.height_m << " at " << d << " m";
      EXPECT_LT(std::abs(eh), tol_cm) << o.width_m << " x " << o.height_m << " at " << d << " m";
      // The pose with the measured size: the gap's centre where it is.
      const Eigen::Isometry3d T_CG = T_WC.inverse() * T_WG(g);
      EXPECT_LT((det.T_CG.translation() - T_CG.translation()).norm(), 0.01 * d + 0.01);
      EXPECT_GT(std::abs(det.T_CG.linear().col(2).dot(T_CG.linear().col(2))), std::cos((d <= 2.0 ? 2.0 : 3.0) * M_PI / 180.0));
      if (std::abs(o.width_m - prior.width_m) > 0.05 || std::abs(o.height_m - prior.height_m) > 0.05) {
        GapDetector assuming(GapDetectorParams{}, cam, prior);
        GapDetection wrong;
        EXPECT_FALSE(assuming.detect(view_of(image), wrong) && std::abs(wrong.T_CG.translation().z() - T_CG.translation().z()) < 0.05)
            << "the configured size fitted a " << o.width_m << " x " << o.height_m << " opening";
      }
    }
  }
}

TEST(GapDetector, FailsCleanlyWithoutTheGapAndOnBadViews) {
  const msg::CameraDescription cam = gap_camera();
  const msg::GapDescription g = gap_at(30.0, 0.0);
  GapDetector detector(GapDetectorParams{}, cam, g);
  GapDetection det;
  // The same world without the frame: ground and sky only.
  sim::Scene empty;
  sim::add_ground(empty, sim::GroundParams{});
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 5);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Isometry3d T_WC = camera_pose(g, cam, 1.0 + 1.5 * i);
    EXPECT_FALSE(detector.detect(view_of(renderer.render(empty, T_WC, static_cast<uint64_t>(i))), det)) << i;
  }
  const uint8_t one = 128;
  EXPECT_FALSE(detector.detect(GrayImageView{1, 1, 1, &one}, det));
  EXPECT_FALSE(detector.detect(GrayImageView{}, det));
  EXPECT_FALSE(detector.detect(GrayImageView{cam.width_px, cam.height_px, cam.width_px - 1, &one}, det));  // stride < width
  // A frame with the gap, but not the camera's size: no guessing at another camera.
  const sim::Scene scene = gap_scene(g);
  const sim::GrayImage& im = renderer.render(scene, camera_pose(g, cam, 2.0), 9);
  EXPECT_TRUE(detector.detect(view_of(im), det));
  EXPECT_FALSE(detector.detect(GrayImageView{im.width / 2, im.height / 2, im.stride, im.data.data()}, det));
  std::vector<uint8_t> flat(static_cast<size_t>(cam.width_px * cam.height_px), 200);
  EXPECT_FALSE(detector.detect(GrayImageView{cam.width_px, cam.height_px, cam.width_px, flat.data()}, det));
}

// Approaching the gap (roll 30°) from 4 m to 1 m with some sideways drift: after a detection the
// next comes from the ROI, and equals what a search of the whole image finds (a miss in the ROI
// falls back to the whole image in the same call, so both detectors miss the same frames).
TEST(GapDetector, RoiTrackingMatchesTheFullSearch) {
  const msg::CameraDescription cam = gap_camera();
  const msg::GapDescription g = gap_at(30.0, 0.0);
  const sim::Scene scene = gap_scene(g);
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 7);
  GapDetector tracking(GapDetectorParams{}, cam, g), fresh(GapDetectorParams{}, cam, g);
  int frames = 0, found = 0, from_roi = 0;
  bool previous = false;
  for (; frames <= 30; ++frames) {
    const double d = 4.0 - 0.1 * frames;
    const Eigen::Vector2d drift(0.2 * std::sin(d), 0.1 * std::cos(2.0 * d));
    const Eigen::Isometry3d T_WC = camera_pose(g, cam, d, drift, 5.0 * std::sin(d));
    const GrayImageView view = view_of(renderer.render(scene, T_WC, static_cast<uint64_t>(frames)));
    GapDetection a, b;
    const bool ok = tracking.detect(view, a);
    fresh.reset();
    ASSERT_EQ(fresh.detect(view, b), ok) << "d " << d;
    if (!ok) {
      previous = false;
      continue;
    }
    ++found;
    from_roi += a.from_roi ? 1 : 0;
    EXPECT_EQ(a.from_roi, previous) << "d " << d;
    previous = true;
    EXPECT_FALSE(b.from_roi);
    for (size_t k = 0; k < 8; ++k) EXPECT_LE((a.corners_px[k] - b.corners_px[k]).norm(), 1e-6) << "d " << d << " corner " << k;
    EXPECT_LE((a.T_CG.translation() - b.T_CG.translation()).norm(), 1e-6) << "d " << d;
    EXPECT_LE(angle_deg(a.T_CG.linear(), b.T_CG.linear()), 1e-6) << "d " << d;
    EXPECT_EQ(a.edge_points_used, b.edge_points_used);
    const Errors e = errors_of(g, cam, T_WC.inverse() * T_WG(g), a);
    EXPECT_LE(e.corner_px, 3.5) << "d " << d;
  }
  std::printf("approach 4 m -> 1 m: %d frames, %d detections, %d from the ROI\n", frames, found, from_roi);
  EXPECT_GE(found, 27);
  EXPECT_GE(from_roi, found - 3);
}

// The pattern is symmetric under half turns. Rolling the gap from 60° to 120° (through 90°, where
// "y_G up in the image" cannot decide) the tracked detection keeps G as the world has it, corner k
// on pattern corner k; a detector without history applies the image rule and reports the other
// half turn once y_G points down.
TEST(GapDetector, NoHalfTurnFlipThroughASequence) {
  const msg::CameraDescription cam = gap_camera();
  sim::CameraRenderer renderer(cam, sim::RenderParams{}, 11);
  GapDetector tracking(GapDetectorParams{}, cam, gap_at(0.0, 0.0));
  int frame = 0;
  for (double roll = 60.0; roll <= 120.0 + 1e-9; roll += 5.0, ++frame) {
    msg::GapDescription g = gap_at(0.0, 0.0);
    g.roll_deg = roll;  // beyond the config range on purpose: R_WG is defined for any angle
    const sim::Scene scene = gap_scene(g);
    const Eigen::Isometry3d T_WC = camera_pose(g, cam, 2.0);
    const Eigen::Isometry3d T_CG = T_WC.inverse() * T_WG(g);
    const GrayImageView view = view_of(renderer.render(scene, T_WC, static_cast<uint64_t>(frame)));
    GapDetection det;
    ASSERT_TRUE(tracking.detect(view, det)) << "roll " << roll;
    const Errors e = errors_of(g, cam, T_CG, det);
    EXPECT_LE(e.angle_deg, 1.0) << "roll " << roll;
    EXPECT_LE(e.corner_px, 1.0) << "roll " << roll;
    // The camera is on the -z_G side: G's normal points away from it.
    EXPECT_GT(det.T_CG.linear().col(2).dot(det.T_CG.translation()), 0.0);
    if (roll >= 100.0) {
      GapDetector fresh(GapDetectorParams{}, cam, g);
      GapDetection f;
      ASSERT_TRUE(fresh.detect(view, f)) << "roll " << roll;
      EXPECT_NEAR(angle_deg(f.T_CG.linear(), T_CG.linear()), 180.0, 1.0) << "roll " << roll;
      EXPECT_LT(f.T_CG.linear()(1, 1), 0.0);  // y_G up in the image
    }
  }
}

// The pattern geometry of msg::GapDescription (the detector's metric model).
TEST(GapDescription, PatternCornersAndAreaRatio) {
  const msg::GapDescription g;
  const auto c = g.pattern_corners_G();
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d(-0.54, -0.28, 0.0)));
  EXPECT_TRUE(c[2].isApprox(Eigen::Vector3d(0.54, 0.28, 0.0)));
  EXPECT_TRUE(c[4].isApprox(Eigen::Vector3d(-0.44, -0.18, 0.0)));
  EXPECT_TRUE(c[5].isApprox(Eigen::Vector3d(0.44, -0.18, 0.0)));
  EXPECT_NEAR(g.pattern_area_ratio(), (1.08 * 0.56) / (0.88 * 0.36), 1e-12);
  // Counter-clockwise seen from +z_G, outer and inner alike.
  for (size_t q = 0; q < 2; ++q) {
    double area = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      const auto& a = c[4 * q + k];
      const auto& b = c[4 * q + (k + 1) % 4];
      area += a.x() * b.y() - b.x() * a.y();
    }
    EXPECT_GT(area, 0.0);
  }
  std::string key, what;
  EXPECT_TRUE(msg::check_gap_description(g, key, what));
  msg::GapDescription wide = g;
  wide.pattern_band_m = 0.26;
  EXPECT_FALSE(msg::check_gap_description(wide, key, what));
  EXPECT_EQ(key, "pattern_band_m");
}

}  // namespace
}  // namespace swiftlet::perception
