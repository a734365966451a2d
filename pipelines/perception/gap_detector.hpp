// SPDX-License-Identifier: Apache-2.0
// Gap detection and pose (A.3.1): the black band of the gap's pattern (msg::GapDescription, Fig.
// A.1) is found as a quadrangle containing another one, and the camera's pose relative to the gap
// follows from their 8 corners of known metric size (PnP, n = 8), refined on all edge points.
//
// Steps of detect():
//  1. Canny edges, in a region of interest around the last detection's corners (grown by
//     roi_margin_px and roi_margin_frac of its size) when there was one; the whole image when
//     there was none or the ROI yields no gap (the thesis' "only when no detection is found, the
//     entire image is searched"). Close edges are grouped first (A.3.1: "group close edges"): the
//     image's dark areas are grown by a pixel (3x3 minimum) before Canny, which swallows the white
//     margin where it is under ~2 px wide (beyond ~2.5 m at f = 168 px) — there Canny would break
//     the band's inner edge and the opening's edge into interleaved dotted fragments — and, only
//     when that finds no gap, the edge map is grown by a pixel too (closing the one-pixel breaks
//     where another edge, the horizon seen through the opening, meets the band's edge).
//  2. Contours: cv::findContours (Suzuki-Abe border following) over the edge map, with the
//     containment hierarchy. Each closed edge curve yields an outer border and a hole border on
//     the same pixels; only the outer borders (even depth) are used.
//  3. Undistortion: contour pixels become rays by the camera's own model (CameraDescription::
//     unproject, any model), then points on the normalized plane z = 1, where the pattern's
//     straight sides are straight. Contours reaching beyond max_ray_angle_deg off the axis are
//     skipped (the normalized plane stretches without bound towards 90°).
//  4. Quadrangles: cv::approxPolyDP (epsilon 0.4, 0.7, then 1x approx_epsilon_frac of the
//     perimeter: the first that gives 4 vertices; tight keeps a short side foreshortened at close
//     range, loose ignores a kink where another edge meets a side), convex, at least
//     min_quad_area_px in the image.
//  5. Nesting: a quadrangle with a quadrangle below it in the hierarchy (at most 4 levels), the
//     ratio of their areas plausible (the grown band inflates it, up to 1.6x at 6 m), and a band
//     darker by min_band_contrast_dn than the white just outside it (this rejects the frame's own
//     outer border and the opening, which nest with the pattern at ratios 2.04 and 1.41).
//  5b. Size (measure_size, ours): the pattern's margin m and band b are known, the opening is
//     not. The homography H taking the unit square to the inner quadrangle's fitted corners (step
//     6) takes the outer corners back to (±(1 + b/a), ±(1 + b/c)), a and c the inner half sizes:
//     exact under any perspective, so a = b/(U − 1), c = b/(V − 1) from the mean |u|, |v|. The
//     opening is 2(a − m) x 2(c − m); the long side becomes x_G; PnP then uses those corners.
//     PnP with those corners starts a Gauss-Newton over pose and both half sizes on all 8 corners.
//     The nesting gates become the ratios plausible for openings in [min_opening_m, max_opening_m].
//  6. Sub-pixel corners: each contour point of a side (less the ends, rounded by Canny) is moved
//     across the edge, starting from the darkest sample on the band's side, to where the intensity
//     first rises through the mean of that dark level and the brightest sample beyond it (bilinear
//     samples every 0.5 px over +-4 px; unbiased for a symmetric blur, and it finds the band's own
//     edge even with the margin and the opening's edge two pixels further). The points become
//     rays, each side a great circle fitted by least squares (the plane through the camera centre
//     that holds the side: a straight line on the normalized plane), points beyond 1 px dropped
//     and refitted; adjacent sides intersect in the corners. The nested check proper: the fitted
//     quadrangles' area ratio (normalized plane) within area_ratio_tol of pattern_area_ratio().
//  7. PnP with the 8 corners on the normalized plane (K = I): cv::solvePnPGeneric with
//     SOLVEPNP_IPPE (both planar solutions), each refined by cv::solvePnPRefineLM, for the two
//     corner assignments a rectangle allows (starting on a long side or on a short side); the
//     lowest pixel reprojection error wins.
//  8. Edge refinement (refine_on_edges): Levenberg-Marquardt (Gauss-Newton, damped) over the
//     6-DOF pose on every edge point of the 8 sides — the residual of a point is f times the sine
//     of its ray's angle to the plane through the camera centre and the side's projected corners
//     (about its pixel distance to the projected side: the equidistant image has f px per radian).
//     Each side's points enter through their 3x3 scatter matrix only, so an iteration costs the
//     same for 100 or 10,000 points.
//  9. Gate: RMS distance in the fisheye image between the measured corners and the projected
//     pattern corners <= max_reprojection_error_px, all corners in front of the camera.
//
// Symmetry: the pattern looks the same after a half turn about x_G, y_G or z_G (and from both
// faces), so four poses fit the same image. The one reported, and the corner order with it, is:
//  - the camera on the -z_G side of the frame (z_G points away from the camera: the gap's normal
//    is the direction a vehicle in front of it passes through; GapDescription::R_WG), and
//  - with a previous detection (tracking), the one of the remaining two closest in attitude to it;
//    without one, y_G (the short side's axis) pointing up in the image (-y_C): for an upright
//    camera this is G as GapDescription::R_WG defines it for any roll in (-90°, 90°).
// corners_px[k] is the image of pattern_corners_G()[k] under that pose (outer 0..3, inner 4..7).
//
// Allocation: OpenCV allocates inside Canny (gradient and hysteresis buffers), findContours (its
// copy of the edge map and the contour storage) and solvePnPGeneric / solvePnPRefineLM (small Mat
// temporaries) on every call, which is why detection runs in its own on-frame task outside the
// rate loop. Our buffers (edge map, contours, point lists) are members: they grow on the first (or
// a larger, busier) frame and are reused after. Never throws: a bad view or degenerate geometry
// returns false.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "pipelines/perception/gray_image_view.hpp"

namespace swiftlet::perception {

struct GapDetectorParams {
  // Canny on 3x3 Sobel, L2 magnitude: 4x the step of a sharp edge whatever its direction. The
  // band's edges step 85..195 DN (band against the white, or against the ground seen through the
  // opening): 340..780; the white frame against the sky steps 30 DN (120) and stays out, so it
  // cannot join the band's outer edge at range.
  double canny_low = 150.0;
  double canny_high = 300.0;
  double approx_epsilon_frac = 0.05;  // loosest approxPolyDP tolerance, share of the perimeter
  double min_quad_area_px = 60.0;     // the inner quadrangle at 6 m is ~200 px²
  // The normalized-plane area ratio departs from the metric one under perspective (a quadrangle
  // nearer the camera on one side); 0.2 stays clear of the opening's 1.41, and the frame's 2.04
  // is rejected by the band check.
  double area_ratio_tol = 0.2;
  double min_band_contrast_dn = 40.0;  // band mean darker than the white outside it by this
  double max_reprojection_error_px = 1.5;  // RMS over the 8 corners
  double roi_margin_px = 24.0;    // ROI: last corners' bounding box grown by this
  double roi_margin_frac = 0.3;   // and by this share of the box's size (motion between frames)
  double max_ray_angle_deg = 80.0;  // contours beyond this angle off the optical axis are skipped
  bool refine_on_edges = true;    // Gauss-Newton on all edge points after PnP (step 8)
  // Size unknown (ours, for the foldable's gap choice, E.4.4): the opening's width and height are
  // measured, only the pattern's margin and band widths are known (step 5b below).
  bool measure_size = false;
  double min_opening_m = 0.05;    // measured sides outside [min, max] are not a gap
  double max_opening_m = 3.0;
  // Memory for one frame's allocations (OpenCV's contours and temporaries) on the detector task's
  // thread: a per-frame arena (core/heap.hpp), so detection never reaches the heap in flight.
  // 0: the heap.
  double arena_mb = 16.0;  // the sim's 752x480 frames peak at ~3 MB (summary gap_detector.arena)

  template <class V> void visit(V& v) {
    v.num("canny_low", canny_low, 0.0, 4080.0, "Canny hysteresis low threshold (3x3 Sobel, L2 magnitude)");
    v.num("canny_high", canny_high, 0.0, 4080.0, "Canny hysteresis high threshold (3x3 Sobel, L2 magnitude)");
    v.num("approx_epsilon_frac", approx_epsilon_frac, 1e-3, 0.2, "quadrangle fit tolerance, share of the perimeter");
    v.num("min_quad_area_px", min_quad_area_px, 1.0, 1e7, "smallest quadrangle considered, px²");
    v.num("area_ratio_tol", area_ratio_tol, 0.0, 1.0, "relative tolerance on the outer/inner area ratio");
    v.num("min_band_contrast_dn", min_band_contrast_dn, 0.0, 255.0, "band darker than the white around it by, DN");
    v.num("max_reprojection_error_px", max_reprojection_error_px, 0.01, 100.0, "RMS corner reprojection gate, px");
    v.num("roi_margin_px", roi_margin_px, 0.0, 1e4, "ROI margin around the last detection, px");
    v.num("roi_margin_frac", roi_margin_frac, 0.0, 10.0, "ROI margin as a share of the last detection's size");
    v.num("max_ray_angle_deg", max_ray_angle_deg, 10.0, 89.0, "contours beyond this angle off the axis are skipped, deg");
    v.flag("refine_on_edges", refine_on_edges, "refine the PnP pose on all edge points (Gauss-Newton)");
    v.flag("measure_size", measure_size, "measure the opening's size (only the pattern's margin and band are known)");
    v.num("min_opening_m", min_opening_m, 0.01, 100.0, "smallest opening side measure_size accepts, m");
    v.num("max_opening_m", max_opening_m, 0.01, 100.0, "largest opening side measure_size accepts, m");
    v.num("arena_mb", arena_mb, 0.0, 4096.0, "per-frame arena for the detector thread's allocations, MB (0: the heap)");
  }
};

struct GapDetection {
  Eigen::Isometry3d T_CG = Eigen::Isometry3d::Identity();  // gap frame G in the camera frame C
  std::array<Eigen::Vector2d, 8> corners_px{};  // measured; pattern_corners_G() order; OpenCV pixels
  double reproj_err_px = 0.0;                   // RMS over the 8 corners
  bool from_roi = false;                        // found in the ROI around the last detection
  int edge_points_used = 0;                     // sub-pixel edge points in the side fits
  double width_m = 0.0;   // the opening's long side (x_G): measured with measure_size, else the description's
  double height_m = 0.0;  // its short side (y_G)
};

class GapDetector {
 public:
  GapDetector(const GapDetectorParams& params, const msg::CameraDescription& camera, const msg::GapDescription& gap);

  // The gap in `image` (the camera's size). False: not found, or the view is empty, inconsistent
  // or not the camera's size; then the next call searches the whole image. Not thread-safe.
  // The contour scratch lives for one call (freed on return), so that everything a frame
  // allocates is freed by its end and a per-frame arena (core/heap.hpp) empties every frame;
  // the full-size edge maps are allocated once, on the first call.
  bool detect(const GrayImageView& image, GapDetection& out);
  // Forget the last detection (the next search covers the whole image, symmetry by the image).
  void reset() { has_last_ = false; }

  const GapDetectorParams& params() const { return params_; }

 private:
  // A convex quadrangle among the contours: its contour and where its 4 vertices lie on it.
  struct Quad {
    int contour = -1;
    std::array<int, 4> vertex{};  // indices into the contour, in the contour's order
    std::array<Eigen::Vector2d, 4> normalized{};
    double area = 0.0;  // on the normalized plane
  };
  // One quadrangle's sides fitted to their sub-pixel edge points, in the contour's order: side k
  // runs from corner k to corner k + 1. Rays are unit vectors in C; a side's points enter through
  // their scatter sum r r^T.
  struct QuadFit {
    std::array<Eigen::Vector3d, 4> corner_ray;
    std::array<Eigen::Matrix3d, 4> scatter;
    int points = 0;
  };
  // Both quadrangles, by "slot": 0..3 the outer's corners, 4..7 the inner's, inner slot 4 + k
  // matched to outer slot k (same winding); side slot k runs from corner slot k to the next
  // corner of the same quadrangle.
  struct Slots {
    std::array<Eigen::Vector3d, 8> corner_ray;
    std::array<Eigen::Matrix3d, 8> scatter;
    int points = 0;
  };
  struct Candidate {
    double score = 0.0;  // relative area-ratio error
    int outer = -1, inner = -1;  // indices into quads_
  };

  bool detect_in(const GrayImageView& image, GapDetection& out);
  void release_scratch();
  bool search(const GrayImageView& image, const cv::Rect& roi, GapDetection& out);
  bool group(const GrayImageView& image, const cv::Mat& edges, const cv::Point& offset, GapDetection& out);
  void find_quads();
  bool pattern_from(const GrayImageView& image, const Quad& outer, const Quad& inner, GapDetection& out);
  bool band_is_dark(const GrayImageView& image, const Quad& outer, const Quad& inner,
                    const std::array<int, 4>& inner_order) const;
  bool fit_quad(const GrayImageView& image, const Quad& q, bool band_inside, QuadFit& fit);
  // measure_size: the inner quadrangle's half sizes along its first and second side from the
  // fitted corners (normalized plane; inner corners in the outer's winding), or false.
  bool measure(const std::array<Eigen::Vector2d, 4>& outer, const std::array<Eigen::Vector2d, 4>& inner,
               Eigen::Vector2d& inner_half) const;
  bool solve(const Slots& slots, GapDetection& out);
  // measure_size: Gauss-Newton over pose and the inner half sizes on the 8 corners' reprojection
  // (the homography's estimate fits the inner corners exactly and the outer ones on average).
  void refine_size(const std::array<Eigen::Vector2d, 8>& measured_px, const std::array<int, 8>& slot, Eigen::Matrix3d& R,
                   Eigen::Vector3d& t);
  // Gauss-Newton on the edge points (step 8); side_slot[j]: the slot of G side j.
  void refine_on_edges(const Slots& slots, const std::array<int, 8>& side_slot, Eigen::Matrix3d& R,
                       Eigen::Vector3d& t) const;

  GapDetectorParams params_;
  msg::CameraDescription camera_;
  msg::GapDescription gap_;                   // with measure_size: the current candidate's size
  std::array<Eigen::Vector3d, 8> corners_G_;  // gap_'s pattern corners
  double area_ratio_ = 1.0;                   // gap_'s (with measure_size: the configured prior's)
  double min_area_ratio_ = 1.0, max_area_ratio_ = 1.0;  // measure_size: over the plausible sizes
  double f_px_ = 1.0;  // pixels per radian near the axis, for residuals in pixels
  double max_ray_z_min_ = 0.0;  // cos(max_ray_angle)

  bool has_last_ = false;
  GapDetection last_;

  cv::Mat edges_;    // full-size edge map; the ROI pass writes its sub-rectangle
  cv::Mat grown_;    // the image with its dark areas grown by a pixel (close edges grouped)
  // Scratch of one detect() call (release_scratch()).
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<cv::Vec4i> hierarchy_;
  std::vector<int> depth_;
  std::vector<cv::Point2f> normalized_;  // one contour on the normalized plane
  std::vector<cv::Point2f> approx_;
  std::vector<Quad> quads_;
  std::vector<int> quad_of_contour_;
  std::vector<Candidate> candidates_;
  std::vector<Eigen::Vector3d> side_rays_;  // one side's sub-pixel edge points as rays
};

}  // namespace swiftlet::perception
