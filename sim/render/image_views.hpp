// SPDX-License-Identifier: Apache-2.0
// Zero-copy views of a GrayImage for OpenCV and the AprilTag library. The views alias the
// image's buffer: they stay valid until the image is resized or destroyed (the renderer keeps
// its output buffer for its whole life and overwrites it on every frame).
#pragma once
#include <apriltag/common/image_types.h>

#include <opencv2/core/mat.hpp>

#include "sim/render/gray_image.hpp"

namespace swiftlet::sim {

inline cv::Mat as_mat(GrayImage& im) {
  return cv::Mat(im.height, im.width, CV_8UC1, im.data.data(), static_cast<size_t>(im.stride));
}
// Read-only by contract: cv::Mat has no const view type.
inline cv::Mat as_mat(const GrayImage& im) {
  return cv::Mat(im.height, im.width, CV_8UC1, const_cast<uint8_t*>(im.data.data()),
                 static_cast<size_t>(im.stride));
}

// AprilTag reads but does not write the detection input. Its detections put the centre of pixel
// (0, 0) at (0.5, 0.5), the camera model (OpenCV) at (0, 0): subtract 0.5 from AprilTag corners
// before using them with msg::CameraDescription or cv::solvePnP (render_tag_test measures this).
inline image_u8_t as_image_u8(const GrayImage& im) {
  return image_u8_t{im.width, im.height, im.stride, const_cast<uint8_t*>(im.data.data())};
}

}  // namespace swiftlet::sim
