// SPDX-License-Identifier: Apache-2.0
// BM_TagDetect/752x480 (DESIGN §6, <= 5 ms; the thesis needed 12.04 ms, Table F.1): one frame of
// the down-looking landing camera — a tag36h11 (150 px across, tilted 15°, turned 30°) warped
// onto a textured ground with exposure noise — through TagDetector with the flight defaults
// (TagDetectorParams{}: decimate 3, refine_edges, one thread). The tag must be found, or the
// benchmark reports an error instead of timing a failure.
// BM_TagDetectDecimate/752x480: the same frame at each decimation (refine_edges on), the
// trade-off behind the default.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipelines/perception/tag_detector.hpp"

namespace {

using namespace swiftlet::perception;

cv::Mat landing_frame() {
  cv::RNG rng(20);
  // Ground: large soft blobs, finer texture on top, then per-pixel exposure noise (sigma 2 DN).
  cv::Mat coarse(15, 24, CV_32F), fine(120, 188, CV_32F), noise(480, 752, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, 70.0, 180.0);
  rng.fill(fine, cv::RNG::UNIFORM, -25.0, 25.0);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
  cv::Mat ground, detail;
  cv::resize(coarse, ground, cv::Size(752, 480), 0.0, 0.0, cv::INTER_CUBIC);
  cv::resize(fine, detail, cv::Size(752, 480), 0.0, 0.0, cv::INTER_LINEAR);
  ground += detail;

  // The printed tag (white margin included), 32 px per cell, onto a 150 px black square.
  const TagFamilyInfo info = tag_family_info(TagFamily::Tag36h11);
  std::vector<uint8_t> cells = tag_cells(TagFamily::Tag36h11, 0);
  const cv::Mat small(info.total_width, info.total_width, CV_8UC1, cells.data());
  cv::Mat tag;
  cv::resize(small, tag, cv::Size(), 32.0, 32.0, cv::INTER_NEAREST);
  tag.convertTo(tag, CV_32F, (230.0 - 25.0) / 255.0, 25.0);  // the pad's black/white radiance
  const double half = 0.5 * 150.0 * info.total_width / info.width_at_border;
  const double turn = 30.0 * M_PI / 180.0, tilt = std::cos(15.0 * M_PI / 180.0);
  std::array<cv::Point2f, 4> src{cv::Point2f(-0.5f, -0.5f), cv::Point2f(tag.cols - 0.5f, -0.5f),
                                 cv::Point2f(tag.cols - 0.5f, tag.rows - 0.5f), cv::Point2f(-0.5f, tag.rows - 0.5f)};
  std::array<cv::Point2f, 4> dst;
  const std::array<std::array<double, 2>, 4> unit{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  for (size_t k = 0; k < 4; ++k) {
    // Foreshortened along the tilt axis, with a little perspective (the far edge shorter).
    const double x = unit[k][0] * half * (1.0 - 0.04 * unit[k][1]), y = unit[k][1] * half * tilt;
    dst[k] = cv::Point2f(static_cast<float>(400.0 + std::cos(turn) * x - std::sin(turn) * y),
                         static_cast<float>(250.0 + std::sin(turn) * x + std::cos(turn) * y));
  }
  const cv::Mat H = cv::getPerspectiveTransform(src.data(), dst.data());
  cv::warpPerspective(tag, ground, H, ground.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  ground += noise;
  cv::Mat frame;
  ground.convertTo(frame, CV_8UC1);  // saturating
  return frame;
}

void run(benchmark::State& state, const TagDetectorParams& params) {
  static const cv::Mat frame = landing_frame();
  TagDetector detector(params);
  const GrayImageView view{frame.cols, frame.rows, static_cast<int>(frame.step[0]), frame.data};
  std::array<TagDetection, 8> found;
  if (detector.detect(view, found).count != 1 || found[0].id != 0) {
    state.SkipWithError("the tag was not detected");
    return;
  }
  for (auto _ : state) {
    const TagDetectResult r = detector.detect(view, found);
    benchmark::DoNotOptimize(r.count);
    benchmark::DoNotOptimize(found.data());
  }
}

void BM_TagDetect(benchmark::State& state) { run(state, TagDetectorParams{}); }
BENCHMARK(BM_TagDetect)->Name("BM_TagDetect/752x480")->Unit(benchmark::kMillisecond);

void BM_TagDetectDecimate(benchmark::State& state) {
  TagDetectorParams params;
  params.decimate = static_cast<double>(state.range(0));
  run(state, params);
}
BENCHMARK(BM_TagDetectDecimate)
    ->Name("BM_TagDetectDecimate/752x480")
    ->ArgName("decimate")
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

}  // namespace
