// SPDX-License-Identifier: Apache-2.0
// Pose of one detected tag of known size from its four corners (App. F.2.2), and the platform
// position in W from it and the vehicle's state estimate:
//
//   p_W = p_WB + R_WB (p_BC + R_BC p_C)                                     (F.2.2)
//
// PnP is OpenCV's IPPE for squares (SOLVEPNP_IPPE_SQUARE: closed form, the better of its two
// planar solutions), optionally refined by Levenberg-Marquardt. The corners are first turned into
// rays by the camera's own model (msg::CameraDescription::unproject: pinhole or equidistant
// fisheye) and PnP runs on the normalized plane z = 1 (K = I), so any model works whose rays to
// the tag are in front of the lens; the reprojection error is measured back in pixels.
//
// Tag frame T: origin at the tag centre; x_T towards the right edge and y_T towards the top edge
// of the tag as printed (as apriltag_to_image() renders it, top row first); z_T out of the
// printed face, towards a camera that sees it. A pad lying face up has z_T = z_W. With s the
// tag size, the detector's corners (tag_detector.hpp: 0 bottom-left, 1 bottom-right, 2 top-right,
// 3 top-left as printed) are at (-s/2,-s/2,0), (s/2,-s/2,0), (s/2,s/2,0), (-s/2,s/2,0) in T.
//
// Pixels: CameraDescription (like OpenCV) puts the centre of pixel (u, v) at (u, v);
// libapriltag at (u + 0.5, v + 0.5). estimate_tag_pose() takes corners as the detector gives
// them and shifts them by kAprilTagToCameraPx. A nested tag's centre is the pad's centre too, so
// p_C is the pad centre whichever tag was seen (its R_CT turns with the inner tag's rotation).
//
// OpenCV allocates inside solvePnP (small cv::Mat temporaries); this runs with the detector in
// the 20 Hz tag task, outside the rate loop. Never throws.
#pragma once
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/camera.hpp"
#include "pipelines/perception/tag_detector.hpp"

namespace swiftlet::perception {

// Camera-model pixel = libapriltag pixel + this (measured: tests/unit/perception).
inline constexpr double kAprilTagToCameraPx = -0.5;

struct TagPoseParams {
  // Side of the square whose corners the detector reports (tag_detector.hpp): for tag36h11 the
  // outer edge of the black border, 8/10 of the printed tag. Default: the sim's 150 cm pad
  // (sim/render/tag_texture.hpp), covered by one tag36h11 whose black border spans 120 cm.
  double tag_size_m = 1.2;
  // A second, smaller tag nested in the pad's centre for the close range has its own size.
  int nested_tag_id = -1;  // -1: none
  double nested_tag_size_m = 0.24;
  bool refine = true;  // LM refinement after IPPE (IPPE alone is exact without noise)
  // Poses reprojecting worse than this (RMS over the corners) are not ok: a wrong decode or a
  // camera model that does not fit the image.
  double max_reprojection_error_px = 2.0;

  template <class V> void visit(V& v) {
    v.num("tag_size_m", tag_size_m, 1e-3, 100.0, "side of the tag's border square (detected corners), m");
    v.num("nested_tag_id", nested_tag_id, -1, 1 << 20, "id of the tag nested in the pad's centre (-1: none)");
    v.num("nested_tag_size_m", nested_tag_size_m, 1e-3, 100.0, "border square of the nested tag, m");
    v.flag("refine", refine, "Levenberg-Marquardt refinement of the IPPE pose");
    v.num("max_reprojection_error_px", max_reprojection_error_px, 0.0, 1e3,
          "RMS corner reprojection error above which the pose is rejected, px");
  }
  double size_of(int id) const { return id == nested_tag_id ? nested_tag_size_m : tag_size_m; }
};

struct TagPose {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();     // tag centre in C, m
  Eigen::Matrix3d R_CT = Eigen::Matrix3d::Identity();  // tag frame T in C
  double reprojection_error_px = 0.0;                // RMS over the four corners
  // false: degenerate corners, a ray behind the lens, the back of the tag or reprojection too large
  bool ok = false;
};

// Corners of the tag in T (the order above).
std::array<Eigen::Vector3d, 4> tag_corners_T(double tag_size_m);

// Pose of a tag of side tag_size_m from corners in the detector's order and pixel convention.
TagPose estimate_tag_pose(const std::array<Eigen::Vector2d, 4>& corners_px, double tag_size_m,
                          const msg::CameraDescription& camera, const TagPoseParams& params);
inline TagPose estimate_tag_pose(const TagDetection& detection, const msg::CameraDescription& camera,
                                 const TagPoseParams& params) {
  return estimate_tag_pose(detection.corners_px, params.size_of(detection.id), camera, params);
}

// The tag in W, from the vehicle pose estimate at the image's capture time and the camera
// mounting T_BC.
struct TagInWorld {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // (F.2.2)
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();
};
TagInWorld tag_in_world(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_BC,
                        const Eigen::Matrix3d& R_BC, const TagPose& pose);
inline TagInWorld tag_in_world(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                               const msg::CameraDescription& camera, const TagPose& pose) {
  return tag_in_world(p_WB, q_WB, camera.p_BC_m, camera.R_BC(), pose);
}

}  // namespace swiftlet::perception
