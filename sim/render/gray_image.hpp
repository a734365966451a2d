// SPDX-License-Identifier: Apache-2.0
// An 8-bit grayscale image with a row stride, the output of the camera renderer. Rows are padded
// to a multiple of 16 bytes; image_views.hpp wraps it as cv::Mat or AprilTag's image_u8_t
// without copying.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace swiftlet::sim {

struct GrayImage {
  int width = 0;
  int height = 0;
  int stride = 0;  // bytes from one row to the next
  std::vector<uint8_t> data;

  GrayImage() = default;
  GrayImage(int w, int h) { resize(w, h); }
  void resize(int w, int h) {
    width = w;
    height = h;
    stride = (w + 15) / 16 * 16;
    data.assign(static_cast<size_t>(stride) * static_cast<size_t>(h), 0);
  }
  uint8_t* row(int y) { return data.data() + static_cast<size_t>(y) * static_cast<size_t>(stride); }
  const uint8_t* row(int y) const { return data.data() + static_cast<size_t>(y) * static_cast<size_t>(stride); }
  uint8_t at(int x, int y) const { return row(y)[x]; }
};

}  // namespace swiftlet::sim
