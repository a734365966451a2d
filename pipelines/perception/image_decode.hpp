// SPDX-License-Identifier: Apache-2.0
// Image files into the detectors (`swiftlet detect tag|gap`): a file's bytes in, an 8-bit grey
// image or one error out. Only the formats a camera or a user's export gives — PNG, JPEG, PNM
// (P1–P6), BMP, TIFF — told from their magic bytes before OpenCV chooses a decoder. Debian's
// OpenCV also carries GDAL and GDCM (DICOM) decoders, which it tries on bytes no other decoder
// claims; GDCM aborts the process (an assert) on some malformed input, found by fuzz_tag_image
// (tests/fuzz/regressions/tag_image/). Pure: no I/O.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace swiftlet::perception {

// "" when the bytes start like one of the accepted formats, else why not.
std::string image_format_error(std::span<const uint8_t> bytes);
// Grey image (CV_8UC1), or empty with `error` set. Never throws.
cv::Mat decode_gray_image(std::span<const uint8_t> bytes, std::string& error);

}  // namespace swiftlet::perception
