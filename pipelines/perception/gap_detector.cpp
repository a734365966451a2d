// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/gap_detector.hpp"

#include <algorithm>
#include <type_traits>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace swiftlet::perception {

namespace {

// The intensity profile across an edge, px: contour pixels lie about a pixel off the band's edge
// (the band is grown by a pixel for grouping, below); 3 px either side reach the flat band and the
// white beyond a one-pixel anti-aliased edge.
constexpr double kProfileHalfPx = 4.0;
constexpr double kProfileStepPx = 0.5;
constexpr int kProfileSamples = 17;
constexpr double kOutlierPx = 1.0;   // edge points farther from their side's fit are dropped

double bilinear(const GrayImageView& im, double x, double y) {
  const int x0 = std::min(static_cast<int>(x), im.width - 2), y0 = std::min(static_cast<int>(y), im.height - 2);
  const double fx = x - x0, fy = y - y0;
  const double top = im.at(x0, y0) + fx * (im.at(x0 + 1, y0) - im.at(x0, y0));
  const double bottom = im.at(x0, y0 + 1) + fx * (im.at(x0 + 1, y0 + 1) - im.at(x0, y0 + 1));
  return top + fy * (bottom - top);
}

bool inside(const GrayImageView& im, const Eigen::Vector2d& p) {
  return p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= im.width - 1.0 && p.y() <= im.height - 1.0;
}

// The band's edge next to contour pixel p, to sub-pixel: along `away` (unit, pointing from the
// band across the edge), from the darkest sample on the band's side to where the intensity first
// rises through the mean of that dark level and the brightest sample beyond it. Starting in the
// band and taking the first rise keeps the edge of the band even where the narrow white margin
// and the opening's own edge follow within two pixels.
bool band_edge(const GrayImageView& im, const Eigen::Vector2d& p, const Eigen::Vector2d& away, double min_contrast,
               Eigen::Vector2d& out) {
  if (!inside(im, p - kProfileHalfPx * away) || !inside(im, p + kProfileHalfPx * away)) return false;
  std::array<double, kProfileSamples> v;
  for (int i = 0; i < kProfileSamples; ++i) {
    const Eigen::Vector2d q = p + (-kProfileHalfPx + kProfileStepPx * i) * away;
    v[static_cast<size_t>(i)] = bilinear(im, q.x(), q.y());
  }
  size_t lo = 0;
  for (size_t i = 1; i <= kProfileSamples / 2; ++i) {
    if (v[i] < v[lo]) lo = i;
  }
  double hi = v[lo];
  for (size_t i = lo; i < v.size(); ++i) hi = std::max(hi, v[i]);
  if (hi - v[lo] < min_contrast) return false;
  const double mid = 0.5 * (v[lo] + hi);
  for (size_t i = lo; i + 1 < v.size(); ++i) {
    if (v[i] < mid && v[i + 1] >= mid) {
      const double s = -kProfileHalfPx + kProfileStepPx * (static_cast<double>(i) + (mid - v[i]) / (v[i + 1] - v[i]));
      out = p + s * away;
      return true;
    }
  }
  return false;
}

// Unit normal of the great circle through rays with scatter sum S (least squares: the smallest
// eigenvector).
Eigen::Vector3d circle_normal(const Eigen::Matrix3d& S) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  return es.eigenvectors().col(0);
}

double signed_area(const std::array<Eigen::Vector2d, 4>& v) {
  double a = 0.0;
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d& p = v[k];
    const Eigen::Vector2d& q = v[(k + 1) % 4];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// The side (numbered by its first corner) joining corners a and b of one quadrangle, local 0..3.
int side_between(int a, int b) { return b == (a + 1) % 4 ? a : b; }

// The pattern's half-turn symmetries: S = diag(s) maps pattern corner k to corner perm[k].
struct Symmetry {
  Eigen::Vector3d diag;
  std::array<int, 4> perm;
};
constexpr int kSymmetries = 4;
const std::array<Symmetry, kSymmetries>& symmetries() {
  static const std::array<Symmetry, kSymmetries> s{{
      {Eigen::Vector3d(1.0, 1.0, 1.0), {0, 1, 2, 3}},
      {Eigen::Vector3d(-1.0, -1.0, 1.0), {2, 3, 0, 1}},  // about z_G
      {Eigen::Vector3d(1.0, -1.0, -1.0), {3, 2, 1, 0}},  // about x_G
      {Eigen::Vector3d(-1.0, 1.0, -1.0), {1, 0, 3, 2}},  // about y_G
  }};
  return s;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

GapDetector::GapDetector(const GapDetectorParams& params, const msg::CameraDescription& camera,
                         const msg::GapDescription& gap)
    : params_(params),
      camera_(camera),
      gap_(gap),
      corners_G_(gap.pattern_corners_G()),
      area_ratio_(gap.pattern_area_ratio()),
      f_px_(0.5 * (camera.fx_px + camera.fy_px)),
      max_ray_z_min_(std::cos(params.max_ray_angle_deg * M_PI / 180.0)) {
  const auto ratio_at = [&](double opening) {
    const double a = 0.5 * opening + gap.pattern_margin_m;
    return (a + gap.pattern_band_m) * (a + gap.pattern_band_m) / (a * a);
  };
  min_area_ratio_ = ratio_at(params.max_opening_m);
  max_area_ratio_ = ratio_at(params.min_opening_m);
}

bool GapDetector::detect(const GrayImageView& image, GapDetection& out) {
  const bool found = detect_in(image, out);
  release_scratch();
  return found;
}

void GapDetector::release_scratch() {
  const auto release = [](auto& v) { std::remove_reference_t<decltype(v)>().swap(v); };
  release(contours_);
  release(hierarchy_);
  release(depth_);
  release(normalized_);
  release(approx_);
  release(quads_);
  release(quad_of_contour_);
  release(candidates_);
  release(side_rays_);
}

bool GapDetector::detect_in(const GrayImageView& image, GapDetection& out) {
  try {
    if (!image.valid() || image.width != camera_.width_px || image.height != camera_.height_px || image.width < 8 ||
        image.height < 8) {
      has_last_ = false;
      return false;
    }
    if (edges_.rows != image.height || edges_.cols != image.width) {
      edges_.create(image.height, image.width, CV_8UC1);
      grown_.create(image.height, image.width, CV_8UC1);
    }
    if (has_last_) {
      Eigen::Vector2d lo = last_.corners_px[0], hi = lo;
      for (const auto& c : last_.corners_px) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
      const Eigen::Vector2d grow = Eigen::Vector2d::Constant(params_.roi_margin_px) + params_.roi_margin_frac * (hi - lo);
      lo -= grow;
      hi += grow;
      const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
      const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
      const int x1 = std::min(image.width, static_cast<int>(std::ceil(hi.x())) + 1);
      const int y1 = std::min(image.height, static_cast<int>(std::ceil(hi.y())) + 1);
      if (x1 - x0 >= 8 && y1 - y0 >= 8 && search(image, cv::Rect(x0, y0, x1 - x0, y1 - y0), out)) {
        out.from_roi = true;
        last_ = out;
        return true;
      }
    }
    if (search(image, cv::Rect(0, 0, image.width, image.height), out)) {
      out.from_roi = false;
      has_last_ = true;
      last_ = out;
      return true;
    }
  } catch (...) {
    // OpenCV asserts (cv::Exception) and allocation failures must not end the flight.
  }
  has_last_ = false;
  return false;
}

bool GapDetector::search(const GrayImageView& image, const cv::Rect& roi, GapDetection& out) {
  // The caller's pixels, borrowed (OpenCV reads them only).
  const cv::Mat frame(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data),
                      static_cast<size_t>(image.stride));
  // Group close edges (A.3.1) before finding them: the pattern's black grown by a pixel (3x3
  // minimum) swallows the white margin where it is under ~2 px wide (beyond ~2.5 m), so the
  // band's inner edge and the opening's edge, which Canny would break into interleaved dotted
  // fragments there, become one closed curve. The sub-pixel step reads the original image.
  cv::Mat grown = grown_(roi), edges = edges_(roi);
  cv::erode(frame(roi), grown, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::Canny(grown, edges, params_.canny_low, params_.canny_high, 3, true);
  if (group(image, edges, roi.tl(), out)) return true;
  // Failing that, the edges grown by a pixel too: this closes the one-pixel breaks Canny leaves
  // where another edge meets a curve (the horizon seen through the opening touching the band's
  // edge), but would merge the band's outer edge with the frame's own beyond ~4 m, so it is not
  // the first pass.
  cv::dilate(edges, grown, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return group(image, grown, roi.tl(), out);
}

bool GapDetector::group(const GrayImageView& image, const cv::Mat& edges, const cv::Point& offset, GapDetection& out) {
  cv::findContours(edges, contours_, hierarchy_, cv::RETR_TREE, cv::CHAIN_APPROX_NONE, offset);
  find_quads();

  // Nested pairs: a quadrangle and one below it in the hierarchy (its edge curve's hole, then the
  // curves inside it), at most 4 levels down.
  candidates_.clear();
  for (size_t o = 0; o < quads_.size(); ++o) {
    const int root = quads_[o].contour;
    int c = hierarchy_[static_cast<size_t>(root)][2];
    while (c >= 0) {
      const int depth = depth_[static_cast<size_t>(c)] - depth_[static_cast<size_t>(root)];
      const int q = quad_of_contour_[static_cast<size_t>(c)];
      if (q >= 0) {
        // The grown band makes the contours' ratio larger than the pattern's (up to 1.6x at 6 m);
        // the fitted corners are checked against the tolerance.
        const double raw = quads_[o].area / quads_[static_cast<size_t>(q)].area;
        const double ratio = raw / area_ratio_;
        const bool plausible = params_.measure_size
                                   ? raw >= min_area_ratio_ * (1.0 - params_.area_ratio_tol) &&
                                         raw <= 2.0 * max_area_ratio_ * (1.0 + params_.area_ratio_tol)
                                   : ratio >= 1.0 - params_.area_ratio_tol && ratio <= 2.0 * (1.0 + params_.area_ratio_tol);
        if (plausible) {
          candidates_.push_back(Candidate{std::abs(ratio - 1.0), static_cast<int>(o), q});
        }
      }
      // Depth-first walk of the subtree below root, down to 4 levels.
      const cv::Vec4i& h = hierarchy_[static_cast<size_t>(c)];
      if (h[2] >= 0 && depth < 4) {
        c = h[2];
        continue;
      }
      while (c >= 0 && c != root && hierarchy_[static_cast<size_t>(c)][0] < 0) c = hierarchy_[static_cast<size_t>(c)][3];
      if (c < 0 || c == root) break;
      c = hierarchy_[static_cast<size_t>(c)][0];
    }
  }
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  // An edge curve gives its quadrangle twice at most (Canny curves two pixels thick in places):
  // the first few candidates are enough.
  const size_t tries = std::min<size_t>(candidates_.size(), 6);
  for (size_t i = 0; i < tries; ++i) {
    const Candidate& c = candidates_[i];
    if (pattern_from(image, quads_[static_cast<size_t>(c.outer)], quads_[static_cast<size_t>(c.inner)], out)) return true;
  }
  return false;
}

void GapDetector::find_quads() {
  const size_t n = contours_.size();
  depth_.assign(n, 0);
  quad_of_contour_.assign(n, -1);
  quads_.clear();
  for (size_t i = 0; i < n; ++i) {
    int d = 0;
    for (int p = hierarchy_[i][3]; p >= 0; p = hierarchy_[static_cast<size_t>(p)][3]) ++d;
    depth_[i] = d;
  }
  for (size_t i = 0; i < n; ++i) {
    const std::vector<cv::Point>& c = contours_[i];
    // Holes (odd depth) repeat their curve's outer border; a side needs a few points.
    if (depth_[i] % 2 != 0 || c.size() < 24) continue;
    if (cv::boundingRect(c).area() < params_.min_quad_area_px) continue;
    normalized_.clear();
    bool in_view = true;
    for (const cv::Point& p : c) {
      const Eigen::Vector3d r = camera_.unproject(Eigen::Vector2d(p.x, p.y));
      if (r.z() < max_ray_z_min_) {
        in_view = false;
        break;
      }
      normalized_.emplace_back(static_cast<float>(r.x() / r.z()), static_cast<float>(r.y() / r.z()));
    }
    if (!in_view) continue;
    const double perimeter = cv::arcLength(normalized_, true);
    // The tolerance that makes it a quadrangle, from tight to loose: tight keeps a short side
    // foreshortened at close range, loose ignores a kink where another edge meets a side.
    for (const double scale : {0.4, 0.7, 1.0}) {
      cv::approxPolyDP(normalized_, approx_, scale * params_.approx_epsilon_frac * perimeter, true);
      if (approx_.size() <= 4) break;
    }
    if (approx_.size() != 4 || !cv::isContourConvex(approx_)) continue;
    if (std::abs(cv::contourArea(c)) < params_.min_quad_area_px) continue;
    Quad q;
    q.contour = static_cast<int>(i);
    bool found = true;
    for (size_t k = 0; k < 4 && found; ++k) {
      // approxPolyDP keeps input points: find where each vertex sits on the contour.
      const auto it = std::find(normalized_.begin(), normalized_.end(), approx_[k]);
      found = it != normalized_.end();
      q.vertex[k] = static_cast<int>(it - normalized_.begin());
      q.normalized[k] = Eigen::Vector2d(approx_[k].x, approx_[k].y);
    }
    if (!found) continue;
    q.area = std::abs(signed_area(q.normalized));
    if (!(q.area > 0.0)) continue;
    quad_of_contour_[i] = static_cast<int>(quads_.size());
    quads_.push_back(q);
  }
}

bool GapDetector::pattern_from(const GrayImageView& image, const Quad& outer, const Quad& inner, GapDetection& out) {
  // Inner corners in the outer's winding, each matched to the outer corner on its diagonal.
  std::array<int, 4> base{0, 1, 2, 3};
  if ((signed_area(outer.normalized) > 0.0) != (signed_area(inner.normalized) > 0.0)) base = {3, 2, 1, 0};
  std::array<int, 4> order{};
  double best = 1e30;
  for (int s = 0; s < 4; ++s) {
    double d = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      d += (outer.normalized[k] - inner.normalized[static_cast<size_t>(base[(k + static_cast<size_t>(s)) % 4])]).squaredNorm();
    }
    if (d < best) {
      best = d;
      for (size_t k = 0; k < 4; ++k) order[k] = base[(k + static_cast<size_t>(s)) % 4];
    }
  }
  if (!band_is_dark(image, outer, inner, order)) return false;

  QuadFit fo, fi;
  if (!fit_quad(image, outer, true, fo) || !fit_quad(image, inner, false, fi)) return false;
  // The nested check proper, on the fitted corners.
  std::array<Eigen::Vector2d, 4> no, ni;
  for (size_t k = 0; k < 4; ++k) {
    no[k] = fo.corner_ray[k].head<2>() / fo.corner_ray[k].z();
    ni[k] = fi.corner_ray[k].head<2>() / fi.corner_ray[k].z();
  }
  if (params_.measure_size) {
    std::array<Eigen::Vector2d, 4> ni_outer_order;
    for (size_t k = 0; k < 4; ++k) ni_outer_order[k] = ni[static_cast<size_t>(order[k])];
    Eigen::Vector2d half;
    if (!measure(no, ni_outer_order, half)) return false;
    // x_G along the long side; PnP's two corner assignments cover which image side that is.
    const double lo = std::min(half.x(), half.y()), hi = std::max(half.x(), half.y());
    gap_.width_m = 2.0 * (hi - gap_.pattern_margin_m);
    gap_.height_m = 2.0 * (lo - gap_.pattern_margin_m);
    if (!(gap_.height_m >= params_.min_opening_m && gap_.width_m <= params_.max_opening_m)) return false;
    corners_G_ = gap_.pattern_corners_G();
  } else {
    const double ratio = std::abs(signed_area(no) / signed_area(ni));
    if (!(std::abs(ratio / area_ratio_ - 1.0) <= params_.area_ratio_tol)) return false;
  }
  Slots slots;
  for (size_t k = 0; k < 4; ++k) {
    slots.corner_ray[k] = fo.corner_ray[k];
    slots.scatter[k] = fo.scatter[k];
    const int a = order[k], b = order[(k + 1) % 4];
    slots.corner_ray[4 + k] = fi.corner_ray[static_cast<size_t>(a)];
    slots.scatter[4 + k] = fi.scatter[static_cast<size_t>(side_between(a, b))];
  }
  slots.points = fo.points + fi.points;
  return solve(slots, out);
}

bool GapDetector::measure(const std::array<Eigen::Vector2d, 4>& outer, const std::array<Eigen::Vector2d, 4>& inner,
                          Eigen::Vector2d& inner_half) const {
  // H: unit square corners s_k -> inner corner k (DLT, h33 = 1: 8 equations for 8 unknowns).
  constexpr double kS[4][2] = {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> rhs;
  for (size_t k = 0; k < 4; ++k) {
    const double x = kS[k][0], y = kS[k][1], u = inner[k].x(), v = inner[k].y();
    const Eigen::Index r = static_cast<Eigen::Index>(2 * k);
    A.row(r) << x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y;
    A.row(r + 1) << 0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y;
    rhs(r) = u;
    rhs(r + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = A.fullPivLu().solve(rhs);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  if (!H.allFinite() || std::abs(H.determinant()) < 1e-12) return false;
  const Eigen::Matrix3d Hinv = H.inverse();
  double U = 0.0, V = 0.0;
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = Hinv * Eigen::Vector3d(outer[k].x(), outer[k].y(), 1.0);
    if (!(std::abs(p.z()) > 1e-12)) return false;
    U += 0.25 * kS[k][0] * p.x() / p.z();
    V += 0.25 * kS[k][1] * p.y() / p.z();
  }
  if (!(U > 1.0 && V > 1.0)) return false;
  inner_half = Eigen::Vector2d(gap_.pattern_band_m / (U - 1.0), gap_.pattern_band_m / (V - 1.0));
  return inner_half.allFinite();
}

bool GapDetector::band_is_dark(const GrayImageView& image, const Quad& outer, const Quad& inner,
                               const std::array<int, 4>& inner_order) const {
  // Along each side at 1/4, 1/2, 3/4: the band's middle, and as far beyond the outer edge as half
  // the band (inside the white: frame_border_m leaves more than a band of white).
  double band = 0.0, white = 0.0;
  int n = 0;
  for (size_t k = 0; k < 4; ++k) {
    for (const double s : {0.25, 0.5, 0.75}) {
      const Eigen::Vector2d o = outer.normalized[k] + s * (outer.normalized[(k + 1) % 4] - outer.normalized[k]);
      const Eigen::Vector2d& i0 = inner.normalized[static_cast<size_t>(inner_order[k])];
      const Eigen::Vector2d& i1 = inner.normalized[static_cast<size_t>(inner_order[(k + 1) % 4])];
      const Eigen::Vector2d i = i0 + s * (i1 - i0);
      const Eigen::Vector2d pb = camera_.project(Eigen::Vector3d((0.5 * (o + i)).x(), (0.5 * (o + i)).y(), 1.0));
      const Eigen::Vector2d pw = camera_.project(Eigen::Vector3d((o + 0.5 * (o - i)).x(), (o + 0.5 * (o - i)).y(), 1.0));
      if (!inside(image, pb) || !inside(image, pw)) continue;
      band += bilinear(image, pb.x(), pb.y());
      white += bilinear(image, pw.x(), pw.y());
      ++n;
    }
  }
  return n >= 6 && (white - band) / n >= params_.min_band_contrast_dn;
}

bool GapDetector::fit_quad(const GrayImageView& image, const Quad& q, bool band_inside, QuadFit& fit) {
  const std::vector<cv::Point>& c = contours_[static_cast<size_t>(q.contour)];
  const int n = static_cast<int>(c.size());
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const int v : q.vertex) centre += 0.25 * Eigen::Vector2d(c[static_cast<size_t>(v)].x, c[static_cast<size_t>(v)].y);
  std::array<Eigen::Vector3d, 4> normal;
  fit.points = 0;
  for (size_t k = 0; k < 4; ++k) {
    const int a = q.vertex[k], len = (q.vertex[(k + 1) % 4] - a + n) % n;
    // Canny rounds the corners: the points next to them are not on the side.
    const int trim = std::max(2, len / 8);
    if (len < 2 * trim + 2) return false;
    side_rays_.clear();
    for (int i = trim; i <= len - trim; ++i) {
      const cv::Point& p = c[static_cast<size_t>((a + i) % n)];
      // Across the contour (its local tangent over +-3 points), pointing away from the band.
      const cv::Point d = c[static_cast<size_t>((a + i + 3) % n)] - c[static_cast<size_t>((a + i - 3 + n) % n)];
      Eigen::Vector2d away(-d.y, d.x);
      if (!(away.norm() > 0.0)) continue;
      away.normalize();
      const Eigen::Vector2d px(p.x, p.y);
      if ((away.dot(centre - px) > 0.0) == band_inside) away = -away;
      Eigen::Vector2d edge;
      if (band_edge(image, px, away, params_.min_band_contrast_dn, edge)) side_rays_.push_back(camera_.unproject(edge));
    }
    if (side_rays_.size() < 3) return false;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const auto& r : side_rays_) S += r * r.transpose();
    Eigen::Vector3d m = circle_normal(S);
    // One pass of outlier rejection (a spur of the edge curve, a point on a neighbouring edge).
    Eigen::Matrix3d S2 = Eigen::Matrix3d::Zero();
    int kept = 0;
    for (const auto& r : side_rays_) {
      if (f_px_ * std::abs(m.dot(r)) <= kOutlierPx) {
        S2 += r * r.transpose();
        ++kept;
      }
    }
    if (kept < 3) return false;
    if (kept < static_cast<int>(side_rays_.size())) m = circle_normal(S2);
    normal[k] = m;
    fit.scatter[k] = S2;
    fit.points += kept;
  }
  for (size_t k = 0; k < 4; ++k) {
    Eigen::Vector3d r = normal[(k + 3) % 4].cross(normal[k]);
    const double len = r.norm();
    if (!(len > 1e-9)) return false;
    r /= len;
    const cv::Point& v = c[static_cast<size_t>(q.vertex[k])];
    if (r.dot(camera_.unproject(Eigen::Vector2d(v.x, v.y))) < 0.0) r = -r;
    if (r.z() < max_ray_z_min_) return false;
    fit.corner_ray[k] = r;
  }
  return true;
}

bool GapDetector::solve(const Slots& slots, GapDetection& out) {
  std::array<Eigen::Vector2d, 8> measured_px;
  for (size_t j = 0; j < 8; ++j) measured_px[j] = camera_.project(slots.corner_ray[j]);
  const auto reprojection = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const std::array<int, 8>& slot) {
    double sq = 0.0;
    for (size_t j = 0; j < 8; ++j) {
      const Eigen::Vector3d p = R * corners_G_[j] + t;
      if (!(p.z() > 0.0)) return 1e30;
      sq += (camera_.project(p) - measured_px[static_cast<size_t>(slot[j])]).squaredNorm();
    }
    return std::sqrt(sq / 8.0);
  };

  std::array<cv::Point3d, 8> object;
  for (size_t j = 0; j < 8; ++j) object[j] = cv::Point3d(corners_G_[j].x(), corners_G_[j].y(), 0.0);
  const cv::Mat object_m(8, 1, CV_64FC3, object.data());
  const cv::Matx33d K = cv::Matx33d::eye();
  double best_err = 1e30;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::array<int, 8> slot{};
  // A rectangle's corners can be assigned starting on a long side or on a short side; the
  // other two assignments are the half turn about z_G of these (resolved below).
  for (int s = 0; s < 2; ++s) {
    std::array<int, 8> a;
    std::array<cv::Point2d, 8> normalized;
    for (size_t k = 0; k < 4; ++k) {
      a[k] = static_cast<int>((k + static_cast<size_t>(s)) % 4);
      a[4 + k] = 4 + a[k];
    }
    for (size_t j = 0; j < 8; ++j) {
      const Eigen::Vector3d& r = slots.corner_ray[static_cast<size_t>(a[j])];
      normalized[j] = cv::Point2d(r.x() / r.z(), r.y() / r.z());
    }
    const cv::Mat image_m(8, 1, CV_64FC2, normalized.data());
    std::vector<cv::Mat> rvecs, tvecs;
    cv::solvePnPGeneric(object_m, image_m, K, cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
    for (size_t i = 0; i < rvecs.size(); ++i) {
      cv::Mat rvec = rvecs[i], tvec = tvecs[i];
      cv::solvePnPRefineLM(object_m, image_m, K, cv::noArray(), rvec, tvec);
      cv::Matx33d Rm;
      cv::Rodrigues(rvec, Rm);
      Eigen::Matrix3d Ri;
      for (int r = 0; r < 3; ++r) {
        for (int col = 0; col < 3; ++col) Ri(r, col) = Rm(r, col);
      }
      const Eigen::Vector3d ti(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
      const double err = reprojection(Ri, ti, a);
      if (err < best_err) {
        best_err = err;
        R = Ri;
        t = ti;
        slot = a;
      }
    }
  }
  if (!(best_err < 1e29)) return false;
  if (params_.measure_size) refine_size(measured_px, slot, R, t);

  // The symmetric poses T S: pattern corner k of T S is where corner perm[k] of T was seen.
  int chosen = -1;
  double chosen_score = -1e30;
  for (int i = 0; i < kSymmetries; ++i) {
    const Symmetry& sym = symmetries()[static_cast<size_t>(i)];
    const Eigen::Matrix3d Rs = R * sym.diag.asDiagonal();
    if (!(Rs.col(2).dot(t) > 0.0)) continue;  // the camera on the -z_G side
    const double score = has_last_ ? (last_.T_CG.linear().transpose() * Rs).trace() : -Rs(1, 1);
    if (score > chosen_score) {
      chosen = i;
      chosen_score = score;
    }
  }
  if (chosen < 0) return false;
  const Symmetry& sym = symmetries()[static_cast<size_t>(chosen)];
  R = R * sym.diag.asDiagonal();
  std::array<int, 8> final_slot;
  for (size_t k = 0; k < 4; ++k) {
    final_slot[k] = slot[static_cast<size_t>(sym.perm[k])];
    final_slot[4 + k] = slot[4 + static_cast<size_t>(sym.perm[k])];
  }
  if (params_.refine_on_edges) {
    std::array<int, 8> side_slot;
    for (size_t q = 0; q < 2; ++q) {
      for (size_t k = 0; k < 4; ++k) {
        const int a = final_slot[4 * q + k] % 4, b = final_slot[4 * q + (k + 1) % 4] % 4;
        side_slot[4 * q + k] = static_cast<int>(4 * q) + side_between(a, b);
      }
    }
    refine_on_edges(slots, side_slot, R, t);
  }
  const double err = reprojection(R, t, final_slot);
  if (!(err <= params_.max_reprojection_error_px) || !R.allFinite() || !t.allFinite()) return false;
  out.T_CG = Eigen::Isometry3d::Identity();
  out.T_CG.linear() = R;
  out.T_CG.translation() = t;
  for (size_t j = 0; j < 8; ++j) out.corners_px[j] = measured_px[static_cast<size_t>(final_slot[j])];
  out.reproj_err_px = err;
  out.edge_points_used = slots.points;
  out.width_m = gap_.width_m;
  out.height_m = gap_.height_m;
  return true;
}

void GapDetector::refine_size(const std::array<Eigen::Vector2d, 8>& measured_px, const std::array<int, 8>& slot,
                              Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  using Vec16 = Eigen::Matrix<double, 16, 1>;
  const double b = gap_.pattern_band_m;
  // x = (rotation increment, translation, inner half sizes along x_G, y_G)
  Eigen::Vector2d half = gap_.pattern_inner_half_m();
  const auto residual = [&](const Eigen::Matrix3d& Rx, const Eigen::Vector3d& tx, const Eigen::Vector2d& h, Vec16& r) {
    constexpr double kSign[4][2] = {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
    for (size_t j = 0; j < 8; ++j) {
      const double grow = j < 4 ? b : 0.0;
      const Eigen::Vector3d c_G(kSign[j % 4][0] * (h.x() + grow), kSign[j % 4][1] * (h.y() + grow), 0.0);
      const Eigen::Vector3d p = Rx * c_G + tx;
      if (!(p.z() > 0.0)) return false;
      r.segment<2>(static_cast<Eigen::Index>(2 * j)) = camera_.project(p) - measured_px[static_cast<size_t>(slot[j])];
    }
    return r.allFinite();
  };
  const auto apply = [&](const Vec8& dx, Eigen::Matrix3d& Rx, Eigen::Vector3d& tx, Eigen::Vector2d& h) {
    Rx = exp_so3(dx.head<3>()) * R;
    tx = t + dx.segment<3>(3);
    h = half + dx.tail<2>();
  };
  Vec16 r0;
  if (!residual(R, t, half, r0)) return;
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix<double, 16, 8> J;
    for (int i = 0; i < 8; ++i) {
      Vec8 dx = Vec8::Zero();
      const double step = i < 3 ? 1e-6 : 1e-6 * std::max(1.0, t.norm());
      dx(i) = step;
      Eigen::Matrix3d Rx;
      Eigen::Vector3d tx;
      Eigen::Vector2d h;
      apply(dx, Rx, tx, h);
      Vec16 ri;
      if (!residual(Rx, tx, h, ri)) return;
      J.col(i) = (ri - r0) / step;
    }
    const Vec8 dx = -(J.transpose() * J + 1e-9 * Eigen::Matrix<double, 8, 8>::Identity()).ldlt().solve(J.transpose() * r0);
    Eigen::Matrix3d Rx;
    Eigen::Vector3d tx;
    Eigen::Vector2d h;
    apply(dx, Rx, tx, h);
    Vec16 r1;
    if (!dx.allFinite() || !residual(Rx, tx, h, r1) || !(r1.squaredNorm() < r0.squaredNorm()) || h.minCoeff() <= 0.0) break;
    R = Rx;
    t = tx;
    half = h;
    r0 = r1;
    if (dx.norm() < 1e-9) break;
  }
  // The long side stays x_G: the assignment chose which image side that is.
  gap_.width_m = 2.0 * (half.x() - gap_.pattern_margin_m);
  gap_.height_m = 2.0 * (half.y() - gap_.pattern_margin_m);
  corners_G_ = gap_.pattern_corners_G();
}

void GapDetector::refine_on_edges(const Slots& slots, const std::array<int, 8>& side_slot, Eigen::Matrix3d& R,
                                  Eigen::Vector3d& t) const {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  // Side j of the pattern joins corners j and the next of its quadrangle; its plane through the
  // camera centre has the normal m_j = P_a x P_b (C). A point's residual is f m_j . r.
  const auto normals = [&](const Eigen::Matrix3d& Rx, const Eigen::Vector3d& tx, std::array<Eigen::Vector3d, 8>& m) {
    for (size_t j = 0; j < 8; ++j) {
      const size_t next = 4 * (j / 4) + (j + 1) % 4;
      m[j] = (Rx * corners_G_[j] + tx).cross(Rx * corners_G_[next] + tx).normalized();
    }
  };
  const auto cost = [&](const std::array<Eigen::Vector3d, 8>& m) {
    double c = 0.0;
    for (size_t j = 0; j < 8; ++j) c += m[j].dot(slots.scatter[static_cast<size_t>(side_slot[j])] * m[j]);
    return c;
  };
  const auto perturbed = [&](const Vec6& d, Eigen::Matrix3d& Rx, Eigen::Vector3d& tx) {
    Rx = exp_so3(d.head<3>()) * R;
    tx = t + d.tail<3>();
  };
  std::array<Eigen::Vector3d, 8> m;
  normals(R, t, m);
  double c0 = cost(m), lambda = 1e-6;
  for (int iter = 0; iter < 10; ++iter) {
    // Numerical Jacobians of the 8 normals (central differences): 12 evaluations of 8 cross products.
    std::array<Eigen::Matrix<double, 3, 6>, 8> J;
    constexpr double h = 1e-7;
    for (int p = 0; p < 6; ++p) {
      Vec6 d = Vec6::Zero();
      std::array<Eigen::Vector3d, 8> mp, mm;
      Eigen::Matrix3d Rx;
      Eigen::Vector3d tx;
      d[p] = h;
      perturbed(d, Rx, tx);
      normals(Rx, tx, mp);
      d[p] = -h;
      perturbed(d, Rx, tx);
      normals(Rx, tx, mm);
      for (size_t j = 0; j < 8; ++j) J[j].col(p) = (mp[j] - mm[j]) / (2.0 * h);
    }
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (size_t j = 0; j < 8; ++j) {
      const Eigen::Matrix3d& S = slots.scatter[static_cast<size_t>(side_slot[j])];
      H += J[j].transpose() * S * J[j];
      g += J[j].transpose() * S * m[j];
    }
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Mat6 A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      const Vec6 d = -A.ldlt().solve(g);
      if (!d.allFinite()) return;
      Eigen::Matrix3d Rx;
      Eigen::Vector3d tx;
      perturbed(d, Rx, tx);
      std::array<Eigen::Vector3d, 8> mx;
      normals(Rx, tx, mx);
      const double cx = cost(mx);
      if (cx <= c0) {
        R = Rx;
        t = tx;
        m = mx;
        improved = true;
        const bool converged = c0 - cx <= 1e-12 * c0 || d.norm() < 1e-10;
        c0 = cx;
        lambda = std::max(lambda * 0.1, 1e-9);
        if (converged) return;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) return;
  }
}

}  // namespace swiftlet::perception
