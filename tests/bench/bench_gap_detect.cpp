// SPDX-License-Identifier: Apache-2.0
// BM_GapDetect/752x480 (DESIGN §6, <= 5 ms; A.3.1: >= 30 Hz onboard): one frame of the gap_830g
// forward fisheye — the gap frame with its pattern 3 m ahead, rolled 30°, over the textured
// ground, exposure noise on — through GapDetector with the flight defaults, searching the whole
// image (no previous detection). BM_GapDetectRoi/752x480: the same frame tracked, searching only
// the ROI around the previous detection. The gap must be found (from the ROI for the second), or
// the benchmark reports an error instead of timing a failure.
#include <benchmark/benchmark.h>

#include "../unit/perception/gap_scene.hpp"
#include "pipelines/perception/gap_detector.hpp"

namespace {

using namespace swiftlet;
using namespace swiftlet::perception;

struct GapFrame {
  msg::CameraDescription camera = testing::gap_camera();
  msg::GapDescription gap = testing::gap_at(30.0, 0.0);
  sim::GrayImage image;
  GapFrame() {
    const sim::Scene scene = testing::gap_scene(gap);
    sim::CameraRenderer renderer(camera, sim::RenderParams{}, 1);
    image = renderer.render(scene, testing::camera_pose(gap, camera, 3.0), 0);
  }
};

const GapFrame& frame() {
  static const GapFrame f;
  return f;
}

void BM_GapDetect(benchmark::State& state) {
  const GapFrame& f = frame();
  GapDetector detector(GapDetectorParams{}, f.camera, f.gap);
  const GrayImageView view = testing::view_of(f.image);
  GapDetection det;
  if (!detector.detect(view, det)) {
    state.SkipWithError("the gap was not detected");
    return;
  }
  for (auto _ : state) {
    detector.reset();
    benchmark::DoNotOptimize(detector.detect(view, det));
    benchmark::DoNotOptimize(det);
  }
}
BENCHMARK(BM_GapDetect)->Name("BM_GapDetect/752x480")->Unit(benchmark::kMillisecond);

void BM_GapDetectRoi(benchmark::State& state) {
  const GapFrame& f = frame();
  GapDetector detector(GapDetectorParams{}, f.camera, f.gap);
  const GrayImageView view = testing::view_of(f.image);
  GapDetection det;
  if (!detector.detect(view, det) || !detector.detect(view, det) || !det.from_roi) {
    state.SkipWithError("the gap was not tracked in the ROI");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.detect(view, det));
    benchmark::DoNotOptimize(det);
  }
  if (!det.from_roi) state.SkipWithError("the ROI lost the gap");
}
BENCHMARK(BM_GapDetectRoi)->Name("BM_GapDetectRoi/752x480")->Unit(benchmark::kMillisecond);

}  // namespace
