// SPDX-License-Identifier: Apache-2.0
// The tag detector on real photos with published corners (tests/data/apriltag), on rendered tags
// of every family, and the guarantees of its interface: corner order, untouched input, bounded
// output, start-up errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "pipelines/perception/tag_detector.hpp"
#include "tag_scene.hpp"

namespace swiftlet::perception {
namespace {

using testing::draw_tag;
using testing::tag_image;
using testing::tag_view;
using testing::view_of;

struct PublishedTag {
  int id = -1;
  std::array<Eigen::Vector2d, 4> corners;
};

// One line per tag: "id, (x0 y0), (x1 y1), (x2 y2), (x3 y3)".
std::vector<PublishedTag> read_published(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<PublishedTag> tags;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    PublishedTag t;
    double x[4], y[4];
    const int n = std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &t.id, &x[0], &y[0], &x[1],
                              &y[1], &x[2], &y[2], &x[3], &y[3]);
    EXPECT_EQ(n, 9) << path << ": " << line;
    for (size_t k = 0; k < 4; ++k) t.corners[k] = Eigen::Vector2d(x[k], y[k]);
    tags.push_back(t);
  }
  return tags;
}

double max_corner_distance(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double d = 0.0;
  for (size_t k = 0; k < 4; ++k) d = std::max(d, (a[k] - b[k]).norm());
  return d;
}

class PublishedCorners : public ::testing::TestWithParam<const char*> {};

// The data README: libapriltag reproduces its regression output with quad_decimate = 1 and
// refine_edges = 0; everything else stays at the flight defaults. Images are read as the CLI
// reads them (OpenCV, grayscale).
TEST_P(PublishedCorners, ReproducedWithinHalfAPixel) {
  const std::string stem = std::string(SWIFTLET_DATA_DIR) + "/apriltag/" + GetParam();
  const cv::Mat image = cv::imread(stem + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty()) << stem << ".jpg";
  const std::vector<PublishedTag> published = read_published(stem + ".txt");
  ASSERT_FALSE(published.empty());

  TagDetectorParams params;
  params.decimate = 1.0;
  params.refine_edges = false;
  TagDetector detector(params);
  std::vector<TagDetection> found(64);
  const TagDetectResult r = detector.detect(view_of(image), found);
  ASSERT_TRUE(r.image_ok);
  ASSERT_EQ(r.count, static_cast<int>(published.size()));
  ASSERT_EQ(r.found, r.count);

  // Match each published tag to the detection nearest in all four corners (ids repeat).
  std::vector<bool> used(static_cast<size_t>(r.count), false);
  double worst = 0.0;
  for (const PublishedTag& p : published) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < r.count; ++i) {
      const double d = max_corner_distance(p.corners, found[static_cast<size_t>(i)].corners_px);
      if (!used[static_cast<size_t>(i)] && d < best_d) {
        best = i;
        best_d = d;
      }
    }
    ASSERT_GE(best, 0);
    used[static_cast<size_t>(best)] = true;
    const TagDetection& d = found[static_cast<size_t>(best)];
    EXPECT_EQ(d.id, p.id);
    EXPECT_EQ(d.family, TagFamily::Tag36h11);
    EXPECT_LE(best_d, 0.5) << "tag at (" << p.corners[0].transpose() << ")";
    worst = std::max(worst, best_d);
  }
  std::printf("%s: %d tags, worst corner %.4f px from the published one\n", GetParam(), r.count, worst);
}

INSTANTIATE_TEST_SUITE_P(RealImages, PublishedCorners,
                         ::testing::Values("33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c"));

// The order documented in tag_detector.hpp: counter-clockwise in the image from the printed
// tag's bottom-left corner, in libapriltag's pixel convention (pixel u spans [u, u+1)).
TEST(TagDetector, CornerOrderAndPixelConvention) {
  constexpr int kCell = 20, kLeft = 100, kTop = 60;
  cv::Mat image(480, 752, CV_8UC1, cv::Scalar(255));
  tag_image(TagFamily::Tag36h11, 5, kCell).copyTo(image(cv::Rect(kLeft, kTop, 10 * kCell, 10 * kCell)));
  TagDetectorParams params;
  params.decimate = 1.0;
  params.refine_edges = false;
  TagDetector detector(params);
  std::array<TagDetection, 4> found;
  ASSERT_EQ(detector.detect(view_of(image), found).count, 1);
  const TagDetection& d = found[0];
  EXPECT_EQ(d.id, 5);
  EXPECT_EQ(d.hamming, 0);
  // The black square covers pixel columns 120..279 and rows 80..239.
  const double l = kLeft + kCell, r = kLeft + 9 * kCell, t = kTop + kCell, b = kTop + 9 * kCell;
  const std::array<Eigen::Vector2d, 4> expected{Eigen::Vector2d(l, b), Eigen::Vector2d(r, b), Eigen::Vector2d(r, t),
                                                Eigen::Vector2d(l, t)};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(d.corners_px[k].x(), expected[k].x(), 0.05) << "corner " << k;
    EXPECT_NEAR(d.corners_px[k].y(), expected[k].y(), 0.05) << "corner " << k;
  }
  EXPECT_NEAR(d.center_px.x(), 0.5 * (l + r), 0.05);
  EXPECT_NEAR(d.center_px.y(), 0.5 * (t + b), 0.05);
}

// Every supported family decodes its own rendered tags (flight decimation; the large families
// with max_hamming 0 to keep the decode table small).
TEST(TagDetector, EveryFamilyDecodes) {
  for (const auto& [name, family] : kTagFamilies) {
    EXPECT_STREQ(tag_family_name(family), name);
    const TagFamilyInfo info = tag_family_info(family);
    TagDetectorParams params;
    params.family = family;
    params.max_hamming = info.ncodes > 5000 ? 0 : 2;
    TagDetector detector(params);
    const int id = info.ncodes - 1;
    cv::Mat image(480, 752, CV_8UC1, cv::Scalar(200));
    const cv::Mat tag = tag_image(family, id, 300 / info.total_width);
    tag.copyTo(image(cv::Rect(200, 100, tag.cols, tag.rows)));
    std::array<TagDetection, 4> found;
    const TagDetectResult r = detector.detect(view_of(image), found);
    ASSERT_EQ(r.count, 1) << name;
    EXPECT_EQ(found[0].id, id) << name;
    EXPECT_EQ(found[0].family, family) << name;
  }
}

// A perspective view with the flight defaults: decimation 3 with edge refinement still lands on
// the true corners (+0.5: libapriltag's convention).
TEST(TagDetector, FlightDefaultsOnAPerspectiveView) {
  msg::CameraDescription camera;
  cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(128));
  const testing::TagView v = tag_view(camera, 3.0, 0.5, 0.3, Eigen::Vector2d(60.0, -40.0));
  draw_tag(image, TagFamily::Tag36h11, 7, 1.2, camera, v.R_CT, v.p_C);
  TagDetector detector;
  std::array<TagDetection, 4> found;
  ASSERT_EQ(detector.detect(view_of(image), found).count, 1);
  EXPECT_EQ(found[0].id, 7);
  const auto truth = testing::true_corners(1.2, camera, v.R_CT, v.p_C);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_LT((found[0].corners_px[k] - truth[k] - Eigen::Vector2d::Constant(0.5)).norm(), 0.3) << "corner " << k;
  }
}

// libapriltag blurs its input in place when sigma != 0 at decimate 1; the detector must not let
// that reach the caller's pixels.
TEST(TagDetector, LeavesTheInputUntouchedWhenBlurring) {
  msg::CameraDescription camera;
  cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(128));
  const testing::TagView v = tag_view(camera, 2.0, 0.3, 0.0);
  draw_tag(image, TagFamily::Tag36h11, 1, 1.2, camera, v.R_CT, v.p_C);
  const cv::Mat before = image.clone();
  for (const double sigma : {0.8, -0.8}) {
    TagDetectorParams params;
    params.decimate = 1.0;
    params.sigma = sigma;
    TagDetector detector(params);
    std::array<TagDetection, 4> found;
    EXPECT_EQ(detector.detect(view_of(image), found).count, 1) << sigma;
    EXPECT_EQ(cv::countNonZero(image != before), 0) << "sigma " << sigma;
  }
}

// When the span is too small the strongest decodes are kept and `found` tells how many there were.
TEST(TagDetector, FullSpanKeepsTheLargestMargins) {
  cv::Mat image(480, 752, CV_8UC1, cv::Scalar(255));
  for (int i = 0; i < 3; ++i) {
    cv::Mat tag = tag_image(TagFamily::Tag36h11, 10 + i, 16);
    // Lower contrast for the first two: smaller decision margins.
    tag.convertTo(tag, -1, 0.4 + 0.3 * i, 100.0 - 30.0 * i);
    tag.copyTo(image(cv::Rect(40 + 230 * i, 150, tag.cols, tag.rows)));
  }
  TagDetector detector;
  std::array<TagDetection, 8> all;
  const TagDetectResult full = detector.detect(view_of(image), all);
  ASSERT_EQ(full.count, 3);
  std::vector<double> margins;
  for (int i = 0; i < 3; ++i) margins.push_back(all[static_cast<size_t>(i)].decision_margin);
  std::sort(margins.begin(), margins.end());
  ASSERT_LT(margins[0], margins[1]);

  std::array<TagDetection, 2> two;
  const TagDetectResult r = detector.detect(view_of(image), two);
  EXPECT_EQ(r.count, 2);
  EXPECT_EQ(r.found, 3);
  for (const TagDetection& d : two) EXPECT_GT(d.decision_margin, margins[0]);

  std::span<TagDetection> none;
  const TagDetectResult z = detector.detect(view_of(image), none);
  EXPECT_EQ(z.count, 0);
  EXPECT_EQ(z.found, 3);
}

TEST(TagDetector, RejectsWhatTheLibraryCannotHonour) {
  TagDetectorParams fractional;
  fractional.decimate = 2.5;
  try {
    TagDetector d(fractional);
    ADD_FAILURE() << "decimate 2.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("decimate"), std::string::npos) << e.what();
  }
  // 4.4 GB of decode table: refused before the library allocates it.
  TagDetectorParams huge;
  huge.family = TagFamily::TagCustom48h12;
  try {
    TagDetector d(huge);
    ADD_FAILURE() << "tagCustom48h12 with max_hamming 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_hamming"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tag_cells(TagFamily::Tag36h11, 587), std::invalid_argument);
  TagDetectorParams one_and_a_half;
  one_and_a_half.decimate = 1.5;
  EXPECT_NO_THROW({ TagDetector d(one_and_a_half); });
}

TEST(TagDetector, EmptyOrTinyImages) {
  TagDetector detector;
  std::array<TagDetection, 4> found;
  const TagDetectResult bad = detector.detect(GrayImageView{}, found);
  EXPECT_FALSE(bad.image_ok);
  EXPECT_EQ(bad.count, 0);
  const uint8_t px[4] = {0, 255, 255, 0};
  EXPECT_FALSE(detector.detect(GrayImageView{2, 2, 1, px}, found).image_ok);  // stride < width
  // libapriltag itself crashes on some of these (a quad image under 3 px on a side).
  for (const double decimate : {1.0, 1.5, 2.0, 3.0, 8.0}) {
    TagDetectorParams params;
    params.decimate = decimate;
    params.max_hamming = 0;
    TagDetector small(params);
    for (int w = 1; w <= 26; w += 1) {
      for (const int h : {1, 2, 3, 4, 5, 6, 9, 17, 480}) {
        std::vector<uint8_t> tiny(static_cast<size_t>(w * h));
        for (size_t i = 0; i < tiny.size(); ++i) tiny[i] = static_cast<uint8_t>(i * 7919 % 256);
        const TagDetectResult r = small.detect(GrayImageView{w, h, w, tiny.data()}, found);
        EXPECT_TRUE(r.image_ok);
        EXPECT_EQ(r.count, 0) << w << "x" << h;
      }
    }
  }
}

}  // namespace
}  // namespace swiftlet::perception
