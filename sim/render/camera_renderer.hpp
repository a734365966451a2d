// SPDX-License-Identifier: Apache-2.0
// The simulated camera: a ray-caster of a Scene for a msg::CameraDescription (pinhole or
// equidistant fisheye) at a camera pose T_WC, producing an 8-bit grayscale image.
//
// Per pixel (sampled at its centre, the pixel coordinates of the camera model): the nearest
// surface along the ray; its texture filtered over the pixel's footprint on it (texture.hpp);
// and, at the borders of planes and holes and the silhouettes of spheres, the pixel's coverage
// (its distance to the edge in pixels, from ray differentials) blended with the surface behind,
// so edges are anti-aliased over one pixel. Boxes (thrown objects, small on the image) are
// supersampled instead: 4x4 rays per pixel give their coverage and mean shading, blended with the
// surface behind the same way. Rays that hit nothing see the background; fisheye
// pixels outside the image circle are black. Then exposure noise: Gaussian, a pure function of
// (seed, frame index, pixel) (pixel_noise.hpp). Motion blur averages `blur_samples` renders at
// poses interpolated over the exposure (the scene itself is frozen during one exposure).
//
// A render may cover only a region of interest, a rectangle or a run of columns per row (the
// event camera renders where brightness can change): its pixels come out as in a full render,
// the rest of the image keeps what it had.
// Rows are split between `threads` threads (row_pool.hpp) created at construction; the output
// image is allocated once. A render does not allocate unless the scene grew since the last one.
// Not thread-safe: one caller at a time.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/camera.hpp"
#include "sim/render/gray_image.hpp"
#include "sim/render/pixel_noise.hpp"
#include "sim/render/pixel_rect.hpp"
#include "sim/render/row_pool.hpp"
#include "sim/render/row_spans.hpp"
#include "sim/render/scene.hpp"

namespace swiftlet::sim {

struct RenderParams {
  double noise_sigma_dn = 2.0;  // exposure noise, 8-bit DN (0 = none)
  int blur_samples = 1;         // renders averaged over the exposure for motion blur (1 = none)
  int threads = 2;              // rendering threads including the caller

  template <class V> void visit(V& v) {
    v.num("noise_sigma_dn", noise_sigma_dn, 0.0, 50.0, "exposure noise standard deviation, DN");
    v.num("blur_samples", blur_samples, 1, 32, "sub-renders averaged over the exposure (1: no motion blur)");
    v.num("threads", threads, 1, 8, "rendering threads");
  }
};

class CameraRenderer {
 public:
  CameraRenderer(const msg::CameraDescription& camera, const RenderParams& params, uint64_t seed);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  // The camera pose of a camera mounted at camera.T_BC() on a body at T_WB.
  static Eigen::Isometry3d T_WC(const Eigen::Isometry3d& T_WB, const msg::CameraDescription& camera) {
    return T_WB * camera.T_BC();
  }

  // One instantaneous exposure at T_WC.
  const GrayImage& render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index);
  // The same, only the pixels of `region` (clipped to the image); the others keep their values.
  const GrayImage& render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index,
                          const PixelRect& region);
  // The same, only the pixels of `spans` (of the image's size; held only during the call).
  const GrayImage& render(const Scene& scene, const Eigen::Isometry3d& T_WC, uint64_t frame_index,
                          const RowSpans& spans);
  // An exposure from T_WC_open to T_WC_close: blur_samples renders at the mid-points of equal
  // sub-intervals (position linear, attitude slerp), averaged.
  const GrayImage& render(const Scene& scene, const Eigen::Isometry3d& T_WC_open,
                          const Eigen::Isometry3d& T_WC_close, uint64_t frame_index);

  const GrayImage& image() const { return image_; }
  const msg::CameraDescription& camera() const { return camera_; }
  const RenderParams& params() const { return params_; }

 private:
  // A plane in C for one pose: hit at t = h / (n . d) along the ray p_C = t d.
  struct PlaneC {
    float nx, ny, nz, h;
    float ux, uy, uz, a_c;  // x_P in C; the camera's x_P coordinate
    float vx, vy, vz, b_c;  // y_P in C; the camera's y_P coordinate
    float hx, hy, gx, gy;   // half size; half hole (-1e30: none)
    float s0, t0, su, sv;   // texel coordinates of the camera's foot point; texels per metre
    float value;
    const Texture* tex;
    int x0, x1, y0, y1;     // pixels the plane can cover (conservative; empty when x0 > x1)
  };
  struct SphereC {
    float cx, cy, cz, r, albedo;
    int x0, x1, y0, y1;  // pixels it can cover (conservative; empty when x0 > x1)
  };
  // A box in its own frame O: rays go to O by R_OC, from the camera's position o_O.
  struct BoxC {
    float R[9];            // R_OC, row-major
    float ox, oy, oz;      // the camera in O
    float hx, hy, hz;      // half size
    float face[6];         // shaded radiance of the faces -x, +x, -y, +y, -z, +z
    int x0, x1, y0, y1;    // pixels it can cover (its bounding sphere's)
  };
  struct BoxSample {
    float coverage, t, radiance;  // share of the sub-rays that hit; their mean distance and radiance
  };
  struct PoseC {
    float lx, ly, lz;  // towards the light, in C
  };
  // The rays of one row and their change per pixel step (ray differentials): pinhole: constant
  // (1/fx, 0, 0) and (0, 1/fy, 0); fisheye: central differences in the ray table.
  struct RowRays {
    const float* d[3];     // x, y, z of the ray per pixel
    const float* up[3];    // the rows above and below (fisheye)
    const float* down[3];
    float v_scale;         // 1 / rows between up and down
  };
  // One row in flight, per thread: the nearest two surfaces of every pixel (structure of arrays,
  // so the per-surface loops vectorize).
  struct RowScratch {
    std::vector<float> dy, dz, d2, d_len, radiance;
    // First hit: a, b = texel s, t (plane) and fs, ft = footprint in texels along s, t; a, b, fs =
    // the unit normal (sphere). Second hit: distance and coverage only.
    std::vector<float> t1, c1, a1, b1, fs1, ft1, t2, c2;
    std::vector<int32_t> id1, id2;
    explicit RowScratch(int w);
  };
  struct HitInputs {
    float a, b, fs, ft;
  };

  void prepare(const Scene& scene, const Eigen::Isometry3d& T_WC, int k);
  void bound(const TexturedPlane& plane, const Eigen::Matrix3d& R_CW, const Eigen::Vector3d& p_WC, PlaneC& pc) const;
  void bound_sphere(const Eigen::Vector3d& c, double r, SphereC& sc) const;
  void bound_sphere(const Eigen::Vector3d& c, double r, int& x0, int& x1, int& y0, int& y1) const;
  void bound_polygon(const Eigen::Vector3d* v, int n, int& x0, int& x1, int& y0, int& y1) const;
  void render_all(const Scene& scene, uint64_t frame_index);
  static void row_job(void* self, int thread, int row_begin, int row_end);
  void render_row(int y, RowScratch& r);
  void render_run(int y, int rx0, int rx1, RowScratch& r);
  void expose(int y, int rx0, int rx1, RowScratch& r);
  template <bool kPinhole>
  void trace_plane(const PlaneC& p, int id, int x0, int x1, const RowRays& rays, RowScratch& r) const;
  void trace_sphere(const SphereC& s, int id, int k, int x0, int x1, const RowRays& rays, RowScratch& r) const;
  void trace_box(const BoxC& b, int id, int x0, int x1, const RowRays& rays, RowScratch& r) const;
  BoxSample box_sample(const BoxC& b, const RowRays& rays, int x) const;
  HitInputs hit_inputs(int id, int k, float t, const RowRays& rays, int x) const;
  float shade(int id, const HitInputs& in, int k) const;

  msg::CameraDescription camera_;
  RenderParams params_;
  uint64_t seed_;
  GrayImage image_;
  RowSpans rect_spans_;                // a rectangle's or the full image's spans
  const RowSpans* spans_ = &rect_spans_;  // the pixels this render covers
  PixelRect region_;                   // their bounding rectangle
  // Rays in C, one array per component. Pinhole: (x - cx) / fx for one row in dx_ (y and z = 1
  // are per row); fisheye: unit rays of every pixel, rows of ray_stride_ with a 4-ray margin on
  // either side for the differences, and lit_ = 0 outside the image circle.
  std::vector<float> dx_, dy_, dz_, lit_;
  std::vector<int> lit_x0_, lit_x1_;  // fisheye: the first and last pixel inside the circle per row
  int ray_stride_ = 0;
  std::unique_ptr<PixelNoise> noise_;
  float pix_rad_;  // angular size of a pixel on the axis, 1 / f
  std::vector<PlaneC> planes_c_;    // [pose][plane]
  std::vector<SphereC> spheres_c_;  // [pose][sphere]
  std::vector<BoxC> boxes_c_;       // [pose][box]
  std::vector<PoseC> poses_c_;
  std::vector<RowScratch> scratch_;  // per thread
  int n_planes_ = 0, n_spheres_ = 0, n_boxes_ = 0, n_poses_ = 1;
  float background_ = 0.0f, ambient_ = 0.0f;
  uint64_t frame_key_ = 0;
  RowPool pool_;
};

}  // namespace swiftlet::sim
