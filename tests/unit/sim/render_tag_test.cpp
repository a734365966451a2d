// SPDX-License-Identifier: Apache-2.0
// The landing pad's AprilTags, rendered and detected by libapriltag itself: the tag seen from 2 m
// decodes with the right id and its corners where the camera model projects them (0.3 px); the nested
// tag keeps the outer one decodable and is found alone at close range.
#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <vector>

#include "render_test_scenes.hpp"

namespace swiftlet::sim {
namespace {

using render_test::body_pose;
using render_test::down_camera;

struct Detection {
  int id;
  double margin;
  Eigen::Vector2d corners[4];
};

class TagDetector {
 public:
  TagDetector() : family_(tag36h11_create()), td_(apriltag_detector_create()) {
    apriltag_detector_add_family(td_, family_);
    td_->quad_decimate = 1.0f;
    td_->nthreads = 1;
  }
  ~TagDetector() {
    apriltag_detector_destroy(td_);
    tag36h11_destroy(family_);
  }
  std::vector<Detection> detect(const GrayImage& im) {
    image_u8_t view = as_image_u8(im);
    zarray_t* dets = apriltag_detector_detect(td_, &view);
    std::vector<Detection> out;
    for (int i = 0; i < zarray_size(dets); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(dets, i, &d);
      Detection r{d->id, d->decision_margin, {}};
      for (int k = 0; k < 4; ++k) r.corners[k] = Eigen::Vector2d(d->p[k][0], d->p[k][1]);
      out.push_back(r);
    }
    apriltag_detections_destroy(dets);
    return out;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* td_;
};

const Detection* find(const std::vector<Detection>& dets, int id) {
  for (const auto& d : dets)
    if (d.id == id) return &d;
  return nullptr;
}

// AprilTag 3 puts the centre of pixel (0, 0) at (0.5, 0.5); the camera model (OpenCV) at (0, 0).
const Eigen::Vector2d kAprilTagPixelCentre(0.5, 0.5);

// Worst distance from each detected corner to the nearest projected true corner of a tag of
// black square size_m centred on the pad (the corner order is the detector's business).
double corner_error_px(const Detection& d, const msg::CameraDescription& cam, const Eigen::Isometry3d& T_WC,
                       const Eigen::Isometry3d& T_WP, double size_m) {
  std::vector<Eigen::Vector2d> truth;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      const Eigen::Vector3d p_W = T_WP * Eigen::Vector3d(0.5 * sx * size_m, 0.5 * sy * size_m, 0.0);
      truth.push_back(cam.project(T_WC.inverse() * p_W));
    }
  double worst = 0.0;
  for (const auto& c : d.corners) {
    double best = 1e9;
    for (const auto& t : truth) best = std::min(best, (c - kAprilTagPixelCentre - t).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(RenderTag, PadTagAt2mIsDetectedWithCornersWhereTheModelProjects) {
  for (bool nested : {false, true}) {
    LandingPad pad;
    const Scene scene = render_test::landing_scene(&pad, 0.4, nested);
    const msg::CameraDescription cam = down_camera();
    RenderParams rp;
    CameraRenderer renderer(cam, rp, 1);
    // 2 m above the pad, off-centre and yawed so the tag is neither axis-aligned nor centred.
    const Eigen::Isometry3d T_WC =
        CameraRenderer::T_WC(body_pose(Eigen::Vector3d(0.3, -0.2, 2.45), 0.4), cam);
    const GrayImage& im = renderer.render(scene, T_WC, 0);
    render_test::maybe_write_preview(im, nested ? "render_pad_nested_2m.png" : "render_pad_2m.png");
    TagDetector detector;
    const std::vector<Detection> dets = detector.detect(im);
    const Detection* outer = find(dets, pad.outer.id);
    ASSERT_NE(outer, nullptr) << "nested " << nested << ", " << dets.size() << " detections";
    EXPECT_GT(outer->margin, 50.0);
    const Eigen::Isometry3d& T_WP = scene.planes[static_cast<size_t>(pad.plane)].T_WP;
    EXPECT_LT(corner_error_px(*outer, cam, T_WC, T_WP, pad.outer.size_m), 0.3);
    if (nested) {
      const Detection* inner = find(dets, pad.inner.id);
      ASSERT_NE(inner, nullptr) << "inner id " << pad.inner.id;
      EXPECT_LT(corner_error_px(*inner, cam, T_WC, T_WP, pad.inner.size_m), 0.3);
    } else {
      EXPECT_EQ(dets.size(), 1u);
    }
  }
}

TEST(RenderTag, NestedTagCarriesTheLastPartOfTheDescent) {
  LandingPad pad;
  const Scene scene = render_test::landing_scene(&pad, 0.4, true);
  ASSERT_GE(pad.inner.id, 0);
  EXPECT_NE(pad.inner.id, pad.outer.id);
  EXPECT_NEAR(pad.inner.size_m, 0.24, 1e-12);
  const msg::CameraDescription cam = down_camera();
  CameraRenderer renderer(cam, RenderParams{}, 2);
  TagDetector detector;
  // Camera 0.35 m above the pad: the outer tag (1.2 m) is far larger than the view.
  const Eigen::Isometry3d T_WC =
      CameraRenderer::T_WC(body_pose(Eigen::Vector3d(0.02, 0.03, 0.8), -0.3), cam);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  render_test::maybe_write_preview(im, "render_pad_nested_close.png");
  const std::vector<Detection> dets = detector.detect(im);
  EXPECT_EQ(find(dets, pad.outer.id), nullptr);
  const Detection* inner = find(dets, pad.inner.id);
  ASSERT_NE(inner, nullptr);
  const Eigen::Isometry3d& T_WP = scene.planes[static_cast<size_t>(pad.plane)].T_WP;
  EXPECT_LT(corner_error_px(*inner, cam, T_WC, T_WP, pad.inner.size_m), 0.3);
}

TEST(RenderTag, OuterTagDecodesFromAfarDespiteTheNestedOne) {
  LandingPad pad;
  const Scene scene = render_test::landing_scene(&pad, 0.4, true);
  const msg::CameraDescription cam = down_camera();
  CameraRenderer renderer(cam, RenderParams{}, 3);
  TagDetector detector;
  // From 1.5 m (the whole tag just in view) to 8 m (the inner tag's cells are 1.4 px wide).
  for (double h : {1.5, 3.0, 5.0, 8.0}) {
    const Eigen::Isometry3d T_WC =
        CameraRenderer::T_WC(body_pose(Eigen::Vector3d(0.1 * h - 0.1, 0.05 * h, 0.45 + h), 1.0), cam);
    const std::vector<Detection> dets = detector.detect(renderer.render(scene, T_WC, 0));
    EXPECT_NE(find(dets, pad.outer.id), nullptr) << "at " << h << " m";
  }
}

TEST(RenderTag, TagCellsFollowTheFamilyLayout) {
  const TagLayout l = tag_layout("tag36h11");
  EXPECT_EQ(l.total_cells, 10);
  EXPECT_EQ(l.border_cells, 8);
  EXPECT_EQ(l.codes, 587);
  const std::vector<bool> cells = tag_cells("tag36h11", 0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(cells[static_cast<size_t>(i)]);            // white border
    EXPECT_FALSE(cells[static_cast<size_t>(10 + 1 + std::min(i, 7))]);  // black border row
  }
  EXPECT_THROW(tag_cells("tag36h11", 587), std::invalid_argument);
  EXPECT_THROW(tag_layout("tagCircle21h7"), std::invalid_argument);
  LandingPadParams big;
  big.tag_size_m = 1.3;  // 1.625 m with its white border: larger than the pad
  Scene scene;
  EXPECT_THROW(add_landing_pad(scene, big), std::invalid_argument);
}

}  // namespace
}  // namespace swiftlet::sim
