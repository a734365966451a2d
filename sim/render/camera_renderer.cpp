// SPDX-License-Identifier: Apache-2.0
#include "sim/render/camera_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/render/simd4.hpp"

namespace swiftlet::sim {

namespace {

constexpr float kNear = 1e-3f;  // m along the ray: nothing closer is seen
// Small chunks: a frame waits only for chunks a worker has claimed, and the shorter a chunk, the
// less likely the worker is preempted (the machine is shared) while it holds one.
constexpr int kChunkRows = 2;

int padded(int w) { return (w + 3) & ~3; }  // rows in whole 4-lane vectors

// Texel coordinate of the camera's foot point, reduced to one tile for repeating textures so that
// float precision does not depend on how far the camera is from the plane's origin.
float reduce(double x, int period, bool repeat) {
  if (!repeat) return static_cast<float>(x);
  const double p = period;
  return static_cast<float>(x - p * std::floor(x / p));
}

}  // namespace

CameraRenderer::RowScratch::RowScratch(int w) {
  const auto n = static_cast<size_t>(padded(w));
  for (auto* v : {&dy, &dz, &d2, &d_len, &radiance, &t1, &c1, &a1, &b1, &fs1, &ft1, &t2, &c2}) v->assign(n, 0.0f);
  id1.assign(n, -1);
  id2.assign(n, -1);
}

CameraRenderer::CameraRenderer(const msg::CameraDescription& camera, const RenderParams& params, uint64_t seed)
    : camera_(camera),
      params_(params),
      seed_(seed),
      image_(camera.width_px, camera.height_px),
      rect_spans_(camera.width_px, camera.height_px),
      noise_(std::make_unique<PixelNoise>()),
      pix_rad_(static_cast<float>(1.0 / std::min(camera.fx_px, camera.fy_px))),
      pool_(std::clamp(params.threads, 1, 64)) {
  if (params_.blur_samples < 1) throw std::invalid_argument("render: blur_samples must be >= 1");
  const int w = camera_.width_px, h = camera_.height_px;
  const int w4 = padded(w);
  if (camera_.model == msg::CameraDescription::Model::Pinhole) {
    dx_.resize(static_cast<size_t>(w4));
    for (int x = 0; x < w4; ++x) dx_[static_cast<size_t>(x)] = static_cast<float>((x - camera_.cx_px) / camera_.fx_px);
  } else {
    // The model extends past the image circle and the image, so the margins and the pixels
    // outside the circle get rays too (their differences stay smooth); lit_ masks them out.
    ray_stride_ = w4 + 8;
    const size_t n = static_cast<size_t>(ray_stride_) * static_cast<size_t>(h);
    dx_.resize(n);
    dy_.resize(n);
    dz_.resize(n);
    lit_.resize(static_cast<size_t>(w4) * static_cast<size_t>(h));
    lit_x0_.assign(static_cast<size_t>(h), w);
    lit_x1_.assign(static_cast<size_t>(h), -1);
    for (int y = 0; y < h; ++y) {
      for (int x = -4; x < w4 + 4; ++x) {
        const Eigen::Vector2d px(x, y);
        const Eigen::Vector3d d = camera_.unproject(px);
        const size_t i = static_cast<size_t>(y) * static_cast<size_t>(ray_stride_) + static_cast<size_t>(x + 4);
        dx_[i] = static_cast<float>(d.x());
        dy_[i] = static_cast<float>(d.y());
        dz_[i] = static_cast<float>(d.z());
        if (x >= 0 && x < w4) {
          const bool lit = x < w && camera_.pixel_in_fov(px);
          lit_[static_cast<size_t>(y) * static_cast<size_t>(w4) + static_cast<size_t>(x)] = lit ? 1.0f : 0.0f;
          if (lit) {
            lit_x0_[static_cast<size_t>(y)] = std::min(lit_x0_[static_cast<size_t>(y)], x);
            lit_x1_[static_cast<size_t>(y)] = std::max(lit_x1_[static_cast<size_t>(y)], x);
          }
        }
      }
    }
  }
  for (int t = 0; t < pool_.threads(); ++t) scratch_.emplace_back(w);
  // Room for a typical world without allocating on the first frames.
  planes_c_.reserve(static_cast<size_t>(16 * params_.blur_samples));
  spheres_c_.reserve(static_cast<size_t>(8 * params_.blur_samples));
  boxes_c_.reserve(static_cast<size_t>(8 * params_.blur_samples));
  poses_c_.resize(static_cast<size_t>(params_.blur_samples));
}

CameraRenderer::~CameraRenderer() = default;

const GrayImage& CameraRenderer::render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index) {
  return render(scene, T_WC, frame_index, PixelRect::full(image_.width, image_.height));
}

const GrayImage& CameraRenderer::render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index,
                                        const PixelRect& region) {
  rect_spans_.clear();
  rect_spans_.add(region);
  return render(scene, T_WC, frame_index, rect_spans_);
}

const GrayImage& CameraRenderer::render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index,
                                        const RowSpans& spans) {
  if (spans.width() != image_.width || spans.height() != image_.height) {
    throw std::invalid_argument("render: the row spans are not of the image's size");
  }
  spans_ = &spans;
  region_ = spans.bounds();
  if (region_.empty()) return image_;
  n_poses_ = 1;
  n_planes_ = static_cast<int>(scene.planes.size());
  n_spheres_ = static_cast<int>(scene.spheres.size());
  n_boxes_ = static_cast<int>(scene.boxes.size());
  if (planes_c_.size() < scene.planes.size()) planes_c_.resize(scene.planes.size());
  if (spheres_c_.size() < scene.spheres.size()) spheres_c_.resize(scene.spheres.size());
  if (boxes_c_.size() < scene.boxes.size()) boxes_c_.resize(scene.boxes.size());
  prepare(scene, T_WC, 0);
  render_all(scene, frame_index);
  return image_;
}

const GrayImage& CameraRenderer::render(const Scene& scene, const Eigen::Isometry3d& T_WC_open,
                                        const Eigen::Isometry3d& T_WC_close, uint64_t frame_index) {
  rect_spans_.fill();
  spans_ = &rect_spans_;
  region_ = rect_spans_.bounds();
  n_poses_ = params_.blur_samples;
  n_planes_ = static_cast<int>(scene.planes.size());
  n_spheres_ = static_cast<int>(scene.spheres.size());
  n_boxes_ = static_cast<int>(scene.boxes.size());
  const size_t k = static_cast<size_t>(n_poses_);
  if (planes_c_.size() < k * scene.planes.size()) planes_c_.resize(k * scene.planes.size());
  if (spheres_c_.size() < k * scene.spheres.size()) spheres_c_.resize(k * scene.spheres.size());
  if (boxes_c_.size() < k * scene.boxes.size()) boxes_c_.resize(k * scene.boxes.size());
  const Eigen::Quaterniond q0(T_WC_open.linear()), q1(T_WC_close.linear());
  for (int i = 0; i < n_poses_; ++i) {
    const double tau = (i + 0.5) / n_poses_;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q0.slerp(tau, q1).toRotationMatrix();
    T.translation() = (1.0 - tau) * T_WC_open.translation() + tau * T_WC_close.translation();
    prepare(scene, T, i);
  }
  render_all(scene, frame_index);
  return image_;
}

void CameraRenderer::prepare(const Scene& scene, const Eigen::Isometry3d& T_WC, int k) {
  const Eigen::Matrix3d R_CW = T_WC.linear().transpose();
  const Eigen::Vector3d p_WC = T_WC.translation();
  for (int i = 0; i < n_planes_; ++i) {
    const TexturedPlane& pl = scene.planes[static_cast<size_t>(i)];
    PlaneC& pc = planes_c_[static_cast<size_t>(k * n_planes_ + i)];
    const Eigen::Matrix3d R_CP = R_CW * pl.T_WP.linear();
    const Eigen::Vector3d p_PC = pl.T_WP.inverse() * p_WC;  // the camera in P
    pc.nx = static_cast<float>(R_CP(0, 2));
    pc.ny = static_cast<float>(R_CP(1, 2));
    pc.nz = static_cast<float>(R_CP(2, 2));
    pc.h = static_cast<float>(-p_PC.z());
    pc.ux = static_cast<float>(R_CP(0, 0));
    pc.uy = static_cast<float>(R_CP(1, 0));
    pc.uz = static_cast<float>(R_CP(2, 0));
    pc.a_c = static_cast<float>(p_PC.x());
    pc.vx = static_cast<float>(R_CP(0, 1));
    pc.vy = static_cast<float>(R_CP(1, 1));
    pc.vz = static_cast<float>(R_CP(2, 1));
    pc.b_c = static_cast<float>(p_PC.y());
    pc.hx = static_cast<float>(0.5 * pl.size_m.x());
    pc.hy = static_cast<float>(0.5 * pl.size_m.y());
    const bool hole = pl.hole_m.x() > 0.0 && pl.hole_m.y() > 0.0;
    pc.gx = hole ? static_cast<float>(0.5 * pl.hole_m.x()) : -1e30f;
    pc.gy = hole ? static_cast<float>(0.5 * pl.hole_m.y()) : -1e30f;
    pc.value = pl.value_dn;
    pc.tex = pl.texture >= 0 ? &scene.textures.at(static_cast<size_t>(pl.texture)) : nullptr;
    bound(pl, R_CW, p_WC, pc);
    if (pc.tex != nullptr) {
      const double su = pc.tex->width() / pl.texture_size_m.x(), sv = pc.tex->height() / pl.texture_size_m.y();
      const bool repeat = pc.tex->wrap() == Texture::Wrap::Repeat;
      pc.su = static_cast<float>(su);
      pc.sv = static_cast<float>(sv);
      pc.s0 = reduce((p_PC.x() - pl.texture_center_m.x() + 0.5 * pl.texture_size_m.x()) * su, pc.tex->width(), repeat);
      pc.t0 = reduce((pl.texture_center_m.y() + 0.5 * pl.texture_size_m.y() - p_PC.y()) * sv, pc.tex->height(), repeat);
    } else {
      pc.su = pc.sv = pc.s0 = pc.t0 = 0.0f;
    }
  }
  for (int i = 0; i < n_spheres_; ++i) {
    const Sphere& s = scene.spheres[static_cast<size_t>(i)];
    SphereC& sc = spheres_c_[static_cast<size_t>(k * n_spheres_ + i)];
    const Eigen::Vector3d c = R_CW * (s.center_W - p_WC);
    sc.cx = static_cast<float>(c.x());
    sc.cy = static_cast<float>(c.y());
    sc.cz = static_cast<float>(c.z());
    sc.r = static_cast<float>(s.radius_m);
    sc.albedo = s.albedo_dn;
    bound_sphere(c, s.radius_m, sc);
  }
  const Eigen::Vector3d l = R_CW * scene.light_dir_W.normalized();
  for (int i = 0; i < n_boxes_; ++i) {
    const Box& b = scene.boxes[static_cast<size_t>(i)];
    BoxC& bc = boxes_c_[static_cast<size_t>(k * n_boxes_ + i)];
    const Eigen::Matrix3d R_OC = b.T_WO.linear().transpose() * T_WC.linear();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) bc.R[3 * r + c] = static_cast<float>(R_OC(r, c));
    const Eigen::Vector3d o = b.T_WO.inverse() * p_WC;
    bc.ox = static_cast<float>(o.x());
    bc.oy = static_cast<float>(o.y());
    bc.oz = static_cast<float>(o.z());
    bc.hx = static_cast<float>(b.half_size_m.x());
    bc.hy = static_cast<float>(b.half_size_m.y());
    bc.hz = static_cast<float>(b.half_size_m.z());
    // Faces -x, +x, ...: normal +-(axis a of O) in C is +-row a of R_OC; Lambert as for spheres.
    for (int f = 0; f < 6; ++f) {
      const double sign = (f % 2 == 0) ? -1.0 : 1.0;
      const double lambert = std::max(0.0, sign * R_OC.row(f / 2).dot(l));
      bc.face[f] = static_cast<float>(b.albedo_dn * (scene.ambient + (1.0 - scene.ambient) * lambert));
    }
    bound_sphere(R_CW * (b.T_WO.translation() - p_WC), b.half_size_m.norm(), bc.x0, bc.x1, bc.y0, bc.y1);
  }
  poses_c_[static_cast<size_t>(k)] = PoseC{static_cast<float>(l.x()), static_cast<float>(l.y()), static_cast<float>(l.z())};
}

// The pixel box (x0..x1, y0..y1) bounding the image of a closed polygon of points in C that lie
// in front of the camera: pinhole: the vertices (straight edges stay straight); fisheye: samples
// along the edges, the margin widened by the longest step between samples (edges bend). Plus 2 px
// for the anti-aliased rim; an empty box (x0 > x1) when it is off the image.
void CameraRenderer::bound_polygon(const Eigen::Vector3d* v, int n, int& x0, int& x1, int& y0, int& y1) const {
  const int w = camera_.width_px, h = camera_.height_px;
  const int per_edge = camera_.model == msg::CameraDescription::Model::Pinhole ? 1 : 16;
  double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30, step = 0.0;
  Eigen::Vector2d prev(0.0, 0.0);
  for (int e = 0; e < n; ++e) {
    for (int i = 0; i < per_edge; ++i) {
      const Eigen::Vector3d q = v[e] + (v[(e + 1) % n] - v[e]) * (static_cast<double>(i) / per_edge);
      const Eigen::Vector2d px = camera_.project(q);
      if (e + i > 0) step = std::max(step, (px - prev).norm());
      prev = px;
      u0 = std::min(u0, px.x());
      u1 = std::max(u1, px.x());
      v0 = std::min(v0, px.y());
      v1 = std::max(v1, px.y());
    }
  }
  step = std::max(step, (camera_.project(v[0]) - prev).norm());
  const double margin = 2.0 + (per_edge > 1 ? 0.5 * step : 0.0);
  u0 -= margin;
  v0 -= margin;
  u1 += margin + 1.0;
  v1 += margin + 1.0;
  if (u1 < 0.0 || u0 > w - 1 || v1 < 0.0 || v0 > h - 1) {
    x0 = 1;
    x1 = 0;
    y0 = 1;
    y1 = 0;
    return;
  }
  x0 = static_cast<int>(std::max(0.0, std::floor(u0)));
  x1 = static_cast<int>(std::min(w - 1.0, std::floor(u1)));
  y0 = static_cast<int>(std::max(0.0, std::floor(v0)));
  y1 = static_cast<int>(std::min(h - 1.0, std::floor(v1)));
}

// The pixels a plane can cover: its rectangle clipped to the part in front of the camera
// (pinhole: z > near; fisheye: z >= 0, where a lens of up to 180° sees), then bounded.
void CameraRenderer::bound(const TexturedPlane& plane, const Eigen::Matrix3d& R_CW, const Eigen::Vector3d& p_WC,
                           PlaneC& pc) const {
  const double z_min = camera_.model == msg::CameraDescription::Model::Pinhole ? 2.0 * kNear : 0.0;
  const Eigen::Vector2d half = 0.5 * plane.size_m;
  const Eigen::Vector2d q[4] = {{-half.x(), -half.y()}, {half.x(), -half.y()}, {half.x(), half.y()}, {-half.x(), half.y()}};
  Eigen::Vector3d c[4];
  for (int i = 0; i < 4; ++i) c[i] = R_CW * (plane.T_WP * Eigen::Vector3d(q[i].x(), q[i].y(), 0.0) - p_WC);
  // Sutherland-Hodgman against z >= z_min: a quadrilateral clips to at most 5 vertices.
  Eigen::Vector3d v[8];
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = c[i];
    const Eigen::Vector3d& b = c[(i + 1) % 4];
    const bool a_in = a.z() >= z_min, b_in = b.z() >= z_min;
    if (a_in) v[n++] = a;
    if (a_in != b_in) v[n++] = a + (b - a) * ((z_min - a.z()) / (b.z() - a.z()));
  }
  if (n < 3) {
    pc.x0 = 1;
    pc.x1 = 0;
    pc.y0 = 1;
    pc.y1 = 0;
    return;
  }
  bound_polygon(v, n, pc.x0, pc.x1, pc.y0, pc.y1);
}

// The pixels a sphere can cover: the image of its cone of directions widened by the rim, or the
// whole image when the cone reaches behind the lens.
void CameraRenderer::bound_sphere(const Eigen::Vector3d& c, double r, SphereC& sc) const {
  bound_sphere(c, r, sc.x0, sc.x1, sc.y0, sc.y1);
}

void CameraRenderer::bound_sphere(const Eigen::Vector3d& c, double r, int& x0, int& x1, int& y0, int& y1) const {
  x0 = 0;
  x1 = camera_.width_px - 1;
  y0 = 0;
  y1 = camera_.height_px - 1;
  const double dist = c.norm();
  if (dist <= 1.01 * r) return;
  const Eigen::Vector3d e = c / dist;
  const double beta = std::asin(r / dist) + 2.0 * pix_rad_;
  const double off_axis = std::acos(std::clamp(e.z(), -1.0, 1.0));
  const double limit = camera_.model == msg::CameraDescription::Model::Pinhole ? 0.5 * M_PI - 0.05 : 0.5 * M_PI;
  if (off_axis + beta >= limit) return;
  const Eigen::Vector3d p1 = e.unitOrthogonal(), p2 = e.cross(p1);
  constexpr int kSamples = 24;
  Eigen::Vector3d v[kSamples];
  for (int i = 0; i < kSamples; ++i) {
    const double phi = 2.0 * M_PI * i / kSamples;
    // A polygon circumscribing the cone's circle (its vertices at beta / cos(pi / n)).
    const double b = std::atan(std::tan(beta) / std::cos(M_PI / kSamples));
    v[i] = std::cos(b) * e + std::sin(b) * (std::cos(phi) * p1 + std::sin(phi) * p2);
  }
  bound_polygon(v, kSamples, x0, x1, y0, y1);
}

void CameraRenderer::render_all(const Scene& scene, uint64_t frame_index) {
  background_ = scene.background_dn;
  ambient_ = scene.ambient;
  frame_key_ = PixelNoise::frame_key(seed_, frame_index);
  pool_.run(region_.y1 - region_.y0 + 1, kChunkRows, &CameraRenderer::row_job, this);
}

void CameraRenderer::row_job(void* self, int thread, int row_begin, int row_end) {
  auto* r = static_cast<CameraRenderer*>(self);
  RowScratch& scratch = r->scratch_[static_cast<size_t>(thread)];
  for (int y = row_begin; y < row_end; ++y) r->render_row(r->region_.y0 + y, scratch);
}

// One row in three passes: trace every surface over the row (nearest two per pixel), shade, and
// expose (noise, quantization). Pixels never depend on each other, so rows can go to any thread.
void CameraRenderer::render_row(int y, RowScratch& r) {
  for (int k = 0, n = spans_->runs(y); k < n; ++k) {
    const RowSpans::Run run = spans_->run(y, k);
    render_run(y, run.x0, run.x1, r);
  }
}

// Pixels rx0..rx1 of row y.
void CameraRenderer::render_run(int y, int rx0, int rx1, RowScratch& r) {
  const int w = image_.width, w4 = padded(w), h = image_.height;
  const bool pinhole = camera_.model == msg::CameraDescription::Model::Pinhole;
  // The scratch lanes the run touches (whole 4-pixel lanes, as the tracers and expose read).
  const int xa = rx0 & ~3, xb = std::min(w4, (rx1 + 4) & ~3);
  RowRays rays{};
  if (pinhole) {
    std::fill(r.dy.begin(), r.dy.end(), static_cast<float>((y - camera_.cy_px) / camera_.fy_px));  // [0]: the row's y
    std::fill(r.dz.begin() + xa, r.dz.begin() + xb, 1.0f);
    rays.d[0] = dx_.data();
    rays.d[1] = r.dy.data();
    rays.d[2] = r.dz.data();
  } else {
    const auto row = [&](int yy) { return static_cast<size_t>(yy) * static_cast<size_t>(ray_stride_) + 4; };
    const int y_up = std::max(y - 1, 0), y_down = std::min(y + 1, h - 1);
    const std::vector<float>* comp[3] = {&dx_, &dy_, &dz_};
    for (int c = 0; c < 3; ++c) {
      rays.d[c] = comp[c]->data() + row(y);
      rays.up[c] = comp[c]->data() + row(y_up);
      rays.down[c] = comp[c]->data() + row(y_down);
    }
    rays.v_scale = 1.0f / static_cast<float>(std::max(1, y_down - y_up));
  }
  {
    const float* dx = rays.d[0];
    const float* dy = rays.d[1];
    const float* dz = rays.d[2];
    float* __restrict d2 = r.d2.data();
    for (int x = xa; x < xb; ++x) d2[x] = dx[x] * dx[x] + dy[x] * dy[x] + dz[x] * dz[x];
    if (n_spheres_ > 0) {
      float* __restrict d_len = r.d_len.data();
      for (int x = xa; x < xb; ++x) d_len[x] = std::sqrt(d2[x]);
    }
  }
  std::fill(r.radiance.begin() + xa, r.radiance.begin() + xb, 0.0f);
  for (int k = 0; k < n_poses_; ++k) {
    std::fill(r.t1.begin() + xa, r.t1.begin() + xb, 1e30f);
    std::fill(r.t2.begin() + xa, r.t2.begin() + xb, 1e30f);
    std::fill(r.id1.begin() + xa, r.id1.begin() + xb, -1);
    std::fill(r.id2.begin() + xa, r.id2.begin() + xb, -1);
    // The fisheye traces only the pixels inside its image circle; both only the region's.
    const int lit0 = std::max(rx0, pinhole ? 0 : lit_x0_[static_cast<size_t>(y)]);
    const int lit1 = std::min(rx1, pinhole ? w - 1 : lit_x1_[static_cast<size_t>(y)]);
    const PlaneC* planes = planes_c_.data() + static_cast<ptrdiff_t>(k) * n_planes_;
    for (int i = 0; i < n_planes_; ++i) {
      const PlaneC& p = planes[i];
      const int x0 = std::max(p.x0, lit0), x1 = std::min(p.x1, lit1);
      if (y < p.y0 || y > p.y1 || x0 > x1) continue;
      if (pinhole) {
        trace_plane<true>(p, i, x0, x1, rays, r);
      } else {
        trace_plane<false>(p, i, x0, x1, rays, r);
      }
    }
    const SphereC* spheres = spheres_c_.data() + static_cast<ptrdiff_t>(k) * n_spheres_;
    for (int i = 0; i < n_spheres_; ++i) {
      const SphereC& sp = spheres[i];
      const int x0 = std::max(sp.x0, lit0), x1 = std::min(sp.x1, lit1);
      if (y >= sp.y0 && y <= sp.y1 && x0 <= x1) trace_sphere(sp, n_planes_ + i, k, x0, x1, rays, r);
    }
    const BoxC* boxes = boxes_c_.data() + static_cast<ptrdiff_t>(k) * n_boxes_;
    for (int i = 0; i < n_boxes_; ++i) {
      const BoxC& b = boxes[i];
      const int x0 = std::max(b.x0, lit0), x1 = std::min(b.x1, lit1);
      if (y >= b.y0 && y <= b.y1 && x0 <= x1) trace_box(b, n_planes_ + n_spheres_ + i, x0, x1, rays, r);
    }
    // Runs of pixels fully covered by one textured plane sample their texture in one tight loop;
    // the rest (edges, spheres, plain planes, background) pixel by pixel.
    const int end = rx1 + 1;
    for (int x = rx0; x < end;) {
      const auto j = static_cast<size_t>(x);
      const int id = r.id1[j];
      if (id >= 0 && id < n_planes_ && r.c1[j] >= 1.0f) {
        const PlaneC& p = planes[id];
        int e = x + 1;
        while (e < end && r.id1[static_cast<size_t>(e)] == id && r.c1[static_cast<size_t>(e)] >= 1.0f) ++e;
        if (p.tex != nullptr) {
          p.tex->sample_run(&r.a1[j], &r.b1[j], &r.fs1[j], &r.ft1[j], &r.radiance[j], e - x);
        } else {
          for (int i = x; i < e; ++i) r.radiance[static_cast<size_t>(i)] += p.value;
        }
        x = e;
        continue;
      }
      float v = background_;
      if (id >= 0) {
        v = shade(id, HitInputs{r.a1[j], r.b1[j], r.fs1[j], r.ft1[j]}, k);
        const float c = r.c1[j];
        if (c < 1.0f) {
          // The surface behind an edge: its shading inputs are recomputed here (edges are rare).
          const int id2 = r.id2[j];
          float behind = background_;
          if (id2 >= 0) {
            behind = r.c2[j] * shade(id2, hit_inputs(id2, k, r.t2[j], rays, x), k) + (1.0f - r.c2[j]) * background_;
          }
          v = c * v + (1.0f - c) * behind;
        }
      }
      r.radiance[j] += v;
      ++x;
    }
  }
  expose(y, rx0, rx1, r);
}

// Noise and quantization, four pixels at a time: one counter hash gives the four noise samples.
void CameraRenderer::expose(int y, int rx0, int rx1, RowScratch& r) {
  using namespace simd4;
  const int w = image_.width, w4 = padded(w);
  uint8_t* out = image_.row(y);
  const float* lit = lit_.empty() ? nullptr : lit_.data() + static_cast<size_t>(y) * static_cast<size_t>(w4);
  const f4 sigma = splat(static_cast<float>(params_.noise_sigma_dn));
  const f4 inv_poses = splat(1.0f / static_cast<float>(n_poses_));
  const f4 zero = splat(0.0f), top = splat(255.0f), half = splat(0.5f);
  const uint64_t group0 = static_cast<uint64_t>(y) * static_cast<uint64_t>(w4 / 4);
  // Whole 4-pixel groups (the noise is drawn per group), written only inside the run.
  const int x_end = rx1 + 1;
  for (int x = rx0 & ~3; x < x_end; x += 4) {
    f4 v = load(r.radiance.data() + x) * inv_poses;
    if (lit != nullptr) v *= load(lit + x);  // black outside the fisheye's image circle
    if (params_.noise_sigma_dn > 0.0) {
      float z[4];
      noise_->gaussian4(frame_key_, group0 + static_cast<uint64_t>(x / 4), z);
      v += sigma * load(z);
    }
    v = min(max(v, zero), top) + half;
    const i4 q = __builtin_convertvector(v, i4);
    const int i0 = std::max(0, rx0 - x), n = std::min(4, std::min(w, x_end) - x);
    for (int i = i0; i < n; ++i) out[x + i] = static_cast<uint8_t>(q[i]);
  }
}

// Per lane: the hit t, the plane coordinates (a, b) and their change per pixel step from the ray
// differentials (dp/du = t (dd/du - d (n.dd/du) / (n.d)), projected on x_P and y_P). The edge
// coverage is the pixel's distance to the border in pixels + 1/2, where a box pixel spans
// |da/du| + |da/dv| across an edge in a; the texture footprint is that span in texels.
template <bool kPinhole>
void CameraRenderer::trace_plane(const PlaneC& p, int id, int x0, int x1, const RowRays& rays, RowScratch& r) const {
  using namespace simd4;
  const f4 nx = splat(p.nx), ny = splat(p.ny), nz = splat(p.nz);
  const f4 ux = splat(p.ux), uy = splat(p.uy), uz = splat(p.uz);
  const f4 vx = splat(p.vx), vy = splat(p.vy), vz = splat(p.vz);
  const f4 h = splat(p.h), a_c = splat(p.a_c), b_c = splat(p.b_c);
  const f4 hx = splat(p.hx), hy = splat(p.hy), gx = splat(p.gx), gy = splat(p.gy);
  const f4 s0 = splat(p.s0), t0 = splat(p.t0), su = splat(p.su), sv = splat(p.sv);
  const f4 near = splat(kNear), none = splat(1e30f), one = splat(1.0f), half = splat(0.5f), zero = splat(0.0f);
  const i4 idv = splat(static_cast<int32_t>(id));
  // Pinhole: one row shares y and z = 1 (folded into constants) and the differentials are
  // constant: n.dd/du = nx / fx, n.dd/dv = ny / fy, and the same for x_P and y_P.
  const float ifx = static_cast<float>(1.0 / camera_.fx_px), ify = static_cast<float>(1.0 / camera_.fy_px);
  const float y0 = rays.d[1][0];
  const f4 n_yz = splat(p.ny * y0 + p.nz), u_yz = splat(p.uy * y0 + p.uz), v_yz = splat(p.vy * y0 + p.vz);
  const f4 nu_c = splat(p.nx * ifx), nv_c = splat(p.ny * ify), uu_c = splat(p.ux * ifx), uv_c = splat(p.uy * ify);
  const f4 vu_c = splat(p.vx * ifx), vv_c = splat(p.vy * ify);
  const f4 v_scale = splat(rays.v_scale);
  // Whole lanes: the rows are padded to a multiple of 4 and the box is conservative anyway.
  for (int x = x0 & ~3; x <= x1; x += 4) {
    const f4 ddx = load(rays.d[0] + x);
    f4 denom, au, av, nu, nv, uu, uv, vu, vv;
    if constexpr (kPinhole) {
      denom = nx * ddx + n_yz;
      au = ux * ddx + u_yz;
      av = vx * ddx + v_yz;
      nu = nu_c;
      nv = nv_c;
      uu = uu_c;
      uv = uv_c;
      vu = vu_c;
      vv = vv_c;
    } else {
      const f4 ddy = load(rays.d[1] + x), ddz = load(rays.d[2] + x);
      denom = nx * ddx + ny * ddy + nz * ddz;
      au = ux * ddx + uy * ddy + uz * ddz;
      av = vx * ddx + vy * ddy + vz * ddz;
      const f4 dux = (load(rays.d[0] + x + 1) - load(rays.d[0] + x - 1)) * half;
      const f4 duy = (load(rays.d[1] + x + 1) - load(rays.d[1] + x - 1)) * half;
      const f4 duz = (load(rays.d[2] + x + 1) - load(rays.d[2] + x - 1)) * half;
      const f4 dvx = (load(rays.down[0] + x) - load(rays.up[0] + x)) * v_scale;
      const f4 dvy = (load(rays.down[1] + x) - load(rays.up[1] + x)) * v_scale;
      const f4 dvz = (load(rays.down[2] + x) - load(rays.up[2] + x)) * v_scale;
      nu = nx * dux + ny * duy + nz * duz;
      nv = nx * dvx + ny * dvy + nz * dvz;
      uu = ux * dux + uy * duy + uz * duz;
      uv = ux * dvx + uy * dvy + uz * dvz;
      vu = vx * dux + vy * duy + vz * duz;
      vv = vx * dvx + vy * dvy + vz * dvz;
    }
    const f4 inv = one / denom;  // +-inf along the plane: t, a, b turn inf/NaN and miss
    const f4 t = h * inv;
    const f4 a = abs(a_c + t * au), b = abs(b_c + t * av);
    // Plane-coordinate span of one pixel across an edge in a (resp. b).
    const f4 at = au * inv, bt = av * inv, t_abs = abs(t);
    const f4 ga = t_abs * (abs(uu - at * nu) + abs(uv - at * nv));
    const f4 gb = t_abs * (abs(vu - bt * nu) + abs(vv - bt * nv));
    // min over the border's edges and max over the hole's, each distance / its span.
    const f4 border = min((hx - a) * gb, (hy - b) * ga), hole = max((a - gx) * gb, (b - gy) * ga);
    const f4 c = min(border, hole) / (ga * gb) + half;
    // Outside the border the ramp is a linearization that breaks down towards the plane's
    // vanishing line (a pixel spanning more of the plane than its distance): no rim there.
    const i4 rim_ok = (c >= half) | ((ga < t_abs) & (gb < t_abs));
    const f4 tn = (t > near) & (c > zero) & rim_ok ? t : none;  // NaN compares false: a miss
    const f4 cn = min(c, one);
    // Insert into the sorted pair (first with its shading inputs, second with its coverage).
    const f4 t1 = load(r.t1.data() + x), c1 = load(r.c1.data() + x);
    const i4 id1 = load(r.id1.data() + x);
    const i4 m1 = tn < t1;
    store(r.t1.data() + x, m1 ? tn : t1);
    store(r.c1.data() + x, m1 ? cn : c1);
    store(r.id1.data() + x, m1 ? idv : id1);
    store(r.a1.data() + x, m1 ? s0 + t * su * au : load(r.a1.data() + x));
    store(r.b1.data() + x, m1 ? t0 - t * sv * av : load(r.b1.data() + x));
    store(r.fs1.data() + x, m1 ? ga * su : load(r.fs1.data() + x));
    store(r.ft1.data() + x, m1 ? gb * sv : load(r.ft1.data() + x));
    const f4 dt = m1 ? t1 : tn;  // the one that competes for second
    const f4 t2 = load(r.t2.data() + x);
    const i4 m2 = dt < t2;
    store(r.t2.data() + x, m2 ? dt : t2);
    store(r.c2.data() + x, m2 ? (m1 ? c1 : cn) : load(r.c2.data() + x));
    store(r.id2.data() + x, m2 ? (m1 ? id1 : idv) : load(r.id2.data() + x));
  }
}

// Spheres are rare and small: scalar, with an isotropic footprint (the pixel's angular size).
void CameraRenderer::trace_sphere(const SphereC& s, int id, int k, int x0, int x1, const RowRays& rays,
                                  RowScratch& r) const {
  const float cc = s.cx * s.cx + s.cy * s.cy + s.cz * s.cz;
  const float* dx = rays.d[0];
  const float* dy = rays.d[1];
  const float* dz = rays.d[2];
  for (int x = x0; x <= x1; ++x) {
    const auto j = static_cast<size_t>(x);
    const float d2 = r.d2[j], d_len = r.d_len[j];
    const float tc = (s.cx * dx[x] + s.cy * dy[x] + s.cz * dz[x]) / d2;  // closest approach
    if (!(tc > kNear) || tc - s.r / d_len >= r.t2[j]) continue;
    const float rho2 = std::max(0.0f, cc - tc * tc * d2);
    const float fp = tc * pix_rad_ * d_len;
    const float r_out = s.r + 0.5f * fp;
    if (rho2 >= r_out * r_out) continue;
    // In front: the near intersection; just outside (the anti-aliased rim): the closest approach.
    const float rho = std::sqrt(rho2);
    const float t = rho < s.r ? tc - std::sqrt(s.r * s.r - rho2) / d_len : tc;
    if (!(t > kNear)) continue;
    const float c = std::min((s.r - rho) / fp + 0.5f, 1.0f);
    if (t < r.t1[j]) {
      r.t2[j] = r.t1[j];
      r.c2[j] = r.c1[j];
      r.id2[j] = r.id1[j];
      r.t1[j] = t;
      r.c1[j] = c;
      r.id1[j] = id;
      const HitInputs in = hit_inputs(id, k, t, rays, x);
      r.a1[j] = in.a;
      r.b1[j] = in.b;
      r.fs1[j] = in.fs;
      r.ft1[j] = in.ft;
    } else {
      r.t2[j] = t;
      r.c2[j] = c;
      r.id2[j] = id;
    }
  }
}

// Boxes are small on the image and have straight silhouettes in any direction, for which the
// plane's ray-differential ramp has no analogue: 4x4 sub-rays per pixel, spread over the pixel by
// the ray differentials, slab-tested in the box's frame. The coverage is the share that hits,
// quantized to 1/16 (plenty against the event camera's ~20 % contrast steps).
CameraRenderer::BoxSample CameraRenderer::box_sample(const BoxC& b, const RowRays& rays, int x) const {
  constexpr int kSub = 4;
  float d[3], du[3], dv[3];
  for (int c = 0; c < 3; ++c) d[c] = rays.d[c][x];
  if (camera_.model == msg::CameraDescription::Model::Pinhole) {
    du[0] = static_cast<float>(1.0 / camera_.fx_px);
    du[1] = du[2] = dv[0] = dv[2] = 0.0f;
    dv[1] = static_cast<float>(1.0 / camera_.fy_px);
  } else {
    for (int c = 0; c < 3; ++c) {
      du[c] = 0.5f * (rays.d[c][x + 1] - rays.d[c][x - 1]);
      dv[c] = rays.v_scale * (rays.down[c][x] - rays.up[c][x]);
    }
  }
  // The centre ray and its differentials in O.
  float o_d[3], o_du[3], o_dv[3];
  for (int r = 0; r < 3; ++r) {
    const float* R = b.R + 3 * r;
    o_d[r] = R[0] * d[0] + R[1] * d[1] + R[2] * d[2];
    o_du[r] = R[0] * du[0] + R[1] * du[1] + R[2] * du[2];
    o_dv[r] = R[0] * dv[0] + R[1] * dv[1] + R[2] * dv[2];
  }
  const float o[3] = {b.ox, b.oy, b.oz}, h[3] = {b.hx, b.hy, b.hz};
  int hits = 0;
  float t_sum = 0.0f, rad_sum = 0.0f;
  for (int sv = 0; sv < kSub; ++sv) {
    const float fv = (static_cast<float>(sv) + 0.5f) / kSub - 0.5f;
    for (int su = 0; su < kSub; ++su) {
      const float fu = (static_cast<float>(su) + 0.5f) / kSub - 0.5f;
      float t_in = -1e30f, t_out = 1e30f;
      int face = 0;
      for (int a = 0; a < 3; ++a) {
        const float da = o_d[a] + fu * o_du[a] + fv * o_dv[a];
        const float inv = 1.0f / da;  // +-inf along a face: the slab is all or nothing
        float t0 = (-h[a] - o[a]) * inv, t1 = (h[a] - o[a]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_in) {
          t_in = t0;
          face = 2 * a + (da > 0.0f ? 0 : 1);  // entering through -a when moving along +a
        }
        t_out = std::min(t_out, t1);
      }
      if (t_in <= t_out && t_in > kNear) {
        ++hits;
        t_sum += t_in;
        rad_sum += b.face[face];
      }
    }
  }
  if (hits == 0) return BoxSample{0.0f, 1e30f, 0.0f};
  const float inv_hits = 1.0f / static_cast<float>(hits);
  return BoxSample{static_cast<float>(hits) / (kSub * kSub), t_sum * inv_hits, rad_sum * inv_hits};
}

// Boxes hold their shaded radiance in the first hit's shading inputs (HitInputs::a).
void CameraRenderer::trace_box(const BoxC& b, int id, int x0, int x1, const RowRays& rays, RowScratch& r) const {
  for (int x = x0; x <= x1; ++x) {
    const auto j = static_cast<size_t>(x);
    const BoxSample s = box_sample(b, rays, x);
    if (s.coverage <= 0.0f || s.t >= r.t2[j]) continue;
    if (s.t < r.t1[j]) {
      r.t2[j] = r.t1[j];
      r.c2[j] = r.c1[j];
      r.id2[j] = r.id1[j];
      r.t1[j] = s.t;
      r.c1[j] = s.coverage;
      r.id1[j] = id;
      r.a1[j] = s.radiance;
      r.b1[j] = r.fs1[j] = r.ft1[j] = 0.0f;
    } else {
      r.t2[j] = s.t;
      r.c2[j] = s.coverage;
      r.id2[j] = id;
    }
  }
}

// trace_plane()'s shading inputs for one pixel (or a sphere's normal, a box's radiance), for the
// surface behind an edge.
CameraRenderer::HitInputs CameraRenderer::hit_inputs(int id, int k, float t, const RowRays& rays, int x) const {
  const float dx = rays.d[0][x], dy = rays.d[1][x], dz = rays.d[2][x];
  if (id >= n_planes_ + n_spheres_) {
    const BoxC& b = boxes_c_[static_cast<size_t>(k * n_boxes_ + id - n_planes_ - n_spheres_)];
    return HitInputs{box_sample(b, rays, x).radiance, 0.0f, 0.0f, 0.0f};
  }
  if (id >= n_planes_) {
    const SphereC& s = spheres_c_[static_cast<size_t>(k * n_spheres_ + id - n_planes_)];
    const float nx = t * dx - s.cx, ny = t * dy - s.cy, nz = t * dz - s.cz;
    const float inv = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
    return HitInputs{nx * inv, ny * inv, nz * inv, 0.0f};
  }
  const PlaneC& p = planes_c_[static_cast<size_t>(k * n_planes_ + id)];
  float du[3], dv[3];
  if (camera_.model == msg::CameraDescription::Model::Pinhole) {
    du[0] = static_cast<float>(1.0 / camera_.fx_px);
    du[1] = du[2] = dv[0] = dv[2] = 0.0f;
    dv[1] = static_cast<float>(1.0 / camera_.fy_px);
  } else {
    for (int c = 0; c < 3; ++c) {
      du[c] = 0.5f * (rays.d[c][x + 1] - rays.d[c][x - 1]);
      dv[c] = rays.v_scale * (rays.down[c][x] - rays.up[c][x]);
    }
  }
  const auto dot = [](float ax, float ay, float az, const float* v) { return ax * v[0] + ay * v[1] + az * v[2]; };
  const float denom = p.nx * dx + p.ny * dy + p.nz * dz;
  const float au = p.ux * dx + p.uy * dy + p.uz * dz, av = p.vx * dx + p.vy * dy + p.vz * dz;
  const float nu = dot(p.nx, p.ny, p.nz, du), nv = dot(p.nx, p.ny, p.nz, dv);
  const float at = au / denom, bt = av / denom, t_abs = std::abs(t);
  const float ga = t_abs * (std::abs(dot(p.ux, p.uy, p.uz, du) - at * nu) + std::abs(dot(p.ux, p.uy, p.uz, dv) - at * nv));
  const float gb = t_abs * (std::abs(dot(p.vx, p.vy, p.vz, du) - bt * nu) + std::abs(dot(p.vx, p.vy, p.vz, dv) - bt * nv));
  return HitInputs{p.s0 + t * p.su * au, p.t0 - t * p.sv * av, ga * p.su, gb * p.sv};
}

inline float CameraRenderer::shade(int id, const HitInputs& in, int k) const {
  if (id < n_planes_) {
    const PlaneC& p = planes_c_[static_cast<size_t>(k * n_planes_ + id)];
    return p.tex != nullptr ? p.tex->sample(in.a, in.b, in.fs, in.ft) : p.value;
  }
  if (id >= n_planes_ + n_spheres_) return in.a;  // a box: shaded when traced
  const SphereC& s = spheres_c_[static_cast<size_t>(k * n_spheres_ + id - n_planes_)];
  const PoseC& l = poses_c_[static_cast<size_t>(k)];
  const float lambert = std::max(0.0f, in.a * l.lx + in.b * l.ly + in.fs * l.lz);
  return s.albedo * (ambient_ + (1.0f - ambient_) * lambert);
}

}  // namespace swiftlet::sim
