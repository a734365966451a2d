// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/image_decode.hpp"

#include <algorithm>
#include <array>
#include <cctype>

#include <opencv2/imgcodecs.hpp>

namespace swiftlet::perception {
namespace {

bool starts_with(std::span<const uint8_t> b, std::initializer_list<uint8_t> magic) {
  return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
}

}  // namespace

std::string image_format_error(std::span<const uint8_t> b) {
  // As OpenCV's own decoders check them, so that the one chosen is the one meant.
  const bool png = starts_with(b, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
  const bool jpeg = starts_with(b, {0xff, 0xd8, 0xff});
  const bool pnm = b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2]) != 0;
  const bool bmp = starts_with(b, {'B', 'M'});
  const bool tiff = starts_with(b, {'I', 'I', 0x2a, 0x00}) || starts_with(b, {'M', 'M', 0x00, 0x2a});
  if (png || jpeg || pnm || bmp || tiff) return "";
  return b.empty() ? "empty file" : "not a PNG, JPEG, PNM, BMP or TIFF image";
}

cv::Mat decode_gray_image(std::span<const uint8_t> bytes, std::string& error) {
  error = image_format_error(bytes);
  if (!error.empty()) return {};
  cv::Mat image;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(bytes.data()));
    image = cv::imdecode(raw, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    error = std::string("cannot decode the image: ") + e.what();
    return {};
  }
  if (image.empty() || image.type() != CV_8UC1) {
    error = "cannot decode the image";
    return {};
  }
  return image;
}

}  // namespace swiftlet::perception
