// SPDX-License-Identifier: Apache-2.0
// Test images of tags with exactly known geometry: the family's cells (libapriltag's own
// rendering) mapped through the homography of a pinhole camera, rendered 4x supersampled and
// box-filtered down so the edges carry no aliasing bias. Pixel convention: OpenCV's (the centre
// of pixel (u, v) at (u, v)), like msg::CameraDescription.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/msg/camera.hpp"
#include "pipelines/perception/gray_image_view.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "pipelines/perception/tag_pose.hpp"

namespace swiftlet::perception::testing {

inline GrayImageView view_of(const cv::Mat& m) {
  return GrayImageView{m.cols, m.rows, static_cast<int>(m.step[0]), m.data};
}

// The printed tag, `px_per_cell` image pixels per cell (nearest), black 0 / white 255.
inline cv::Mat tag_image(TagFamily family, int id, int px_per_cell) {
  const TagFamilyInfo info = tag_family_info(family);
  std::vector<uint8_t> cells = tag_cells(family, id);
  const cv::Mat small(info.total_width, info.total_width, CV_8UC1, cells.data());
  cv::Mat big;
  cv::resize(small, big, cv::Size(), px_per_cell, px_per_cell, cv::INTER_NEAREST);
  return big;
}

// Draws the tag (border square of side tag_size_m, frame T as in tag_pose.hpp) seen by a pinhole
// `camera` at pose (R_CT, p_C) over `background` (grayscale, the camera's size).
inline void draw_tag(cv::Mat& image, TagFamily family, int id, double tag_size_m, const msg::CameraDescription& camera,
                     const Eigen::Matrix3d& R_CT, const Eigen::Vector3d& p_C) {
  constexpr int kS = 32;  // source pixels per cell
  constexpr double kQ = 4.0;  // supersampling
  const TagFamilyInfo info = tag_family_info(family);
  const cv::Mat src = tag_image(family, id, kS);
  const double n = info.total_width, cell = tag_size_m / info.width_at_border;
  // Source pixel (u, v) -> plane point (X, Y) in T: cell column (u + 0.5) / S from the left,
  // row (v + 0.5) / S from the top (y_T up).
  Eigen::Matrix3d A;
  A << cell / kS, 0.0, (0.5 / kS - 0.5 * n) * cell, 0.0, -cell / kS, -(0.5 / kS - 0.5 * n) * cell, 0.0, 0.0, 1.0;
  Eigen::Matrix3d K;
  K << camera.fx_px, 0.0, camera.cx_px, 0.0, camera.fy_px, camera.cy_px, 0.0, 0.0, 1.0;
  Eigen::Matrix3d G;
  G.col(0) = R_CT.col(0);
  G.col(1) = R_CT.col(1);
  G.col(2) = p_C;
  // Low-resolution pixel x is the mean of supersampled pixels Qx .. Qx+Q-1 (centre Qx + (Q-1)/2).
  Eigen::Matrix3d D;
  D << kQ, 0.0, 0.5 * (kQ - 1.0), 0.0, kQ, 0.5 * (kQ - 1.0), 0.0, 0.0, 1.0;
  const Eigen::Matrix3d H = D * K * G * A;
  cv::Matx33d Hcv;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Hcv(r, c) = H(r, c);
  }
  cv::Mat hi;
  cv::resize(image, hi, cv::Size(), kQ, kQ, cv::INTER_NEAREST);
  cv::warpPerspective(src, hi, Hcv, hi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::resize(hi, image, image.size(), 0.0, 0.0, cv::INTER_AREA);
}

// Where the detector's corners of that tag are, in the camera model's pixel convention.
inline std::array<Eigen::Vector2d, 4> true_corners(double tag_size_m, const msg::CameraDescription& camera,
                                                   const Eigen::Matrix3d& R_CT, const Eigen::Vector3d& p_C) {
  std::array<Eigen::Vector2d, 4> px;
  const auto corners_T = tag_corners_T(tag_size_m);
  for (size_t k = 0; k < 4; ++k) px[k] = camera.project(Eigen::Vector3d(R_CT * corners_T[k] + p_C));
  return px;
}

// A camera looking at the tag's face from `distance_m`, the tag tilted by `tilt_rad` about x_T
// and turned by `yaw_rad` about z_T, its centre at `offset_px` from the principal point.
struct TagView {
  Eigen::Matrix3d R_CT;
  Eigen::Vector3d p_C;
};
inline TagView tag_view(const msg::CameraDescription& camera, double distance_m, double tilt_rad, double yaw_rad,
                        Eigen::Vector2d offset_px = Eigen::Vector2d::Zero()) {
  // Facing the camera: z_T = -z_C, y_T = -y_C (upright in the image), x_T = x_C.
  const Eigen::Matrix3d R_facing = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  TagView v;
  v.R_CT = R_facing * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix() *
           Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  v.p_C = distance_m * Eigen::Vector3d(offset_px.x() / camera.fx_px, offset_px.y() / camera.fy_px, 1.0);
  return v;
}

}  // namespace swiftlet::perception::testing
