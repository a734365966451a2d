// SPDX-License-Identifier: Apache-2.0
// A borrowed 8-bit grayscale image: rows of `width` bytes, `stride` bytes apart. Detectors read
// the caller's pixels through it (a rendered frame, a driver buffer, a cv::Mat) without a copy.
#pragma once
#include <cstdint>

namespace swiftlet::perception {

struct GrayImageView {
  int width = 0;
  int height = 0;
  int stride = 0;  // bytes from one row to the next, >= width
  const uint8_t* data = nullptr;

  bool valid() const { return data != nullptr && width > 0 && height > 0 && stride >= width; }
  uint8_t at(int x, int y) const { return data[static_cast<long>(y) * stride + x]; }
};

}  // namespace swiftlet::perception
