// SPDX-License-Identifier: Apache-2.0
// `swiftlet detect tag`'s input path: any bytes as an image file, decoded as the command does
// (perception::decode_gray_image: the format gate, then cv::imdecode to grey), then, when it decodes, the flight's AprilTag detector
// (pipelines/perception/tag_detector.hpp, default parameters) on it. OpenCV sizes its buffer from
// the header before decoding, so images are capped at 1024 x 1024 pixels
// (OPENCV_IO_MAX_IMAGE_PIXELS, read once when OpenCV loads: set here and the process re-executed)
// to keep iterations fast. Detections must be of the family, inside its id range, above the
// margin, within the bits corrected, at finite corners.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pipelines/perception/image_decode.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

constexpr const char* kMaxPixelsVar = "OPENCV_IO_MAX_IMAGE_PIXELS";
constexpr const char* kMaxPixels = "1048576";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** argv) {
  if (std::getenv(kMaxPixelsVar) == nullptr) {
    setenv(kMaxPixelsVar, kMaxPixels, 1);
    execv("/proc/self/exe", *argv);  // returns only on failure: then run uncapped
  }
  cv::setNumThreads(0);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // a decoder's complaint per input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swiftlet::perception;
  static TagDetector detector;  // the decode table is built once (tag36h11: 34 MB)
  static std::array<TagDetection, 64> detections;

  std::string error;
  const cv::Mat image = decode_gray_image({data, size}, error);
  if (image.empty()) {
    FUZZ_CHECK(!error.empty());
    return 0;
  }
  FUZZ_CHECK(image.type() == CV_8UC1);
  const GrayImageView view{image.cols, image.rows, static_cast<int>(image.step[0]), image.data};
  const TagDetectResult r = detector.detect(view, detections);
  FUZZ_CHECK(r.image_ok && r.count >= 0 && r.count <= r.found && r.count <= static_cast<int>(detections.size()));
  const TagFamilyInfo family = tag_family_info(detector.params().family);
  for (int i = 0; i < r.count; ++i) {
    const TagDetection& d = detections[static_cast<size_t>(i)];
    FUZZ_CHECK(d.family == detector.params().family && d.id >= 0 && d.id < family.ncodes);
    FUZZ_CHECK(d.decision_margin >= detector.params().min_decision_margin);
    FUZZ_CHECK(d.hamming >= 0 && d.hamming <= detector.params().max_hamming);
    for (const Eigen::Vector2d& c : d.corners_px) FUZZ_CHECK(std::isfinite(c.x()) && std::isfinite(c.y()));
  }
  return 0;
}
