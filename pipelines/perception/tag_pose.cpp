// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/tag_pose.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace swiftlet::perception {

std::array<Eigen::Vector3d, 4> tag_corners_T(double tag_size_m) {
  const double h = 0.5 * tag_size_m;
  return {Eigen::Vector3d(-h, -h, 0.0), Eigen::Vector3d(h, -h, 0.0), Eigen::Vector3d(h, h, 0.0),
          Eigen::Vector3d(-h, h, 0.0)};
}

TagPose estimate_tag_pose(const std::array<Eigen::Vector2d, 4>& corners_px, double tag_size_m,
                          const msg::CameraDescription& camera, const TagPoseParams& params) {
  TagPose pose;
  // IPPE_SQUARE requires the object points (-h, h), (h, h), (h, -h), (-h, -h): in T those are
  // our corners 3, 2, 1, 0, so feeding the image corners reversed keeps its frame equal to T.
  const std::array<Eigen::Vector3d, 4> corners_T = tag_corners_T(tag_size_m);
  std::array<Eigen::Vector2d, 4> corners_cam;  // camera-model pixel convention
  std::array<cv::Point3d, 4> object;
  std::array<cv::Point2d, 4> normalized;
  for (size_t k = 0; k < 4; ++k) {
    corners_cam[k] = corners_px[k] + Eigen::Vector2d::Constant(kAprilTagToCameraPx);
    if (!corners_cam[k].allFinite() || !camera.pixel_in_fov(corners_cam[k])) return pose;
  }
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d& P = corners_T[3 - k];
    const Eigen::Vector3d ray = camera.unproject(corners_cam[3 - k]);
    if (!(ray.z() > 1e-6)) return pose;  // the normalized plane cannot hold it
    object[k] = cv::Point3d(P.x(), P.y(), P.z());
    normalized[k] = cv::Point2d(ray.x() / ray.z(), ray.y() / ray.z());
  }
  const cv::Matx33d K = cv::Matx33d::eye();
  const cv::Mat object_m(4, 1, CV_64FC3, object.data());
  const cv::Mat image_m(4, 1, CV_64FC2, normalized.data());
  cv::Vec3d rvec, tvec;
  try {
    if (!cv::solvePnP(object_m, image_m, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE)) return pose;
    if (params.refine) cv::solvePnPRefineLM(object_m, image_m, K, cv::noArray(), rvec, tvec);
  } catch (const cv::Exception&) {
    return pose;  // OpenCV asserts on degenerate input; a bad frame must not end the flight
  }
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.R_CT(r, c) = R(r, c);
  }
  pose.p_C = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);

  double sq = 0.0;
  bool in_front = true;
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = pose.R_CT * corners_T[k] + pose.p_C;
    in_front = in_front && p.z() > 0.0;
    sq += (camera.project(p) - corners_cam[k]).squaredNorm();
  }
  pose.reprojection_error_px = std::sqrt(sq / 4.0);
  // The printed face must look at the camera (the detector only decodes the front; a back view can
  // only be an artefact of degenerate corners).
  const bool facing = pose.R_CT.col(2).dot(pose.p_C) < 0.0;
  pose.ok = in_front && facing && pose.p_C.allFinite() && pose.R_CT.allFinite() &&
            pose.reprojection_error_px <= params.max_reprojection_error_px;
  return pose;
}

TagInWorld tag_in_world(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_BC,
                        const Eigen::Matrix3d& R_BC, const TagPose& pose) {
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  TagInWorld out;
  out.p_W = p_WB + R_WB * (p_BC + R_BC * pose.p_C);
  out.R_WT = R_WB * R_BC * pose.R_CT;
  return out;
}

}  // namespace swiftlet::perception
