// SPDX-License-Identifier: Apache-2.0
// BM_RenderFrame/752x480 (DESIGN §6, <= 4 ms): the landing camera's view — a down-looking
// 752x480 pinhole (f = 376 px) 3 m above the landing pad on the textured ground, exposure noise
// on, no motion blur, 2 rendering threads. BM_RenderFrameFisheye/752x480: the gap camera's view —
// a forward 180° equidistant fisheye over the ground, walls, a gap frame with its opening and a
// ball. Wall-clock time (the render spans two threads); the CPU column is the whole process's.
// Variants: one thread (the cost on one core), and 4-sample motion blur.
#include <benchmark/benchmark.h>

#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/render/tag_texture.hpp"

namespace {

using namespace swiftlet;

Eigen::Isometry3d pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

msg::CameraDescription down_camera() {
  msg::CameraDescription c;
  c.fx_px = c.fy_px = 376.0;
  c.cx_px = 375.5;
  c.cy_px = 239.5;
  c.tilt_down_deg = 90.0;
  return c;
}

sim::Scene landing_scene() {
  sim::Scene scene;
  sim::add_ground(scene, sim::GroundParams{});
  sim::add_landing_pad(scene, sim::LandingPadParams{}, pose(Eigen::Vector3d(0.0, 0.0, 0.4), 0.0));
  return scene;
}

void run(benchmark::State& state, const msg::CameraDescription& cam, const sim::Scene& scene,
         const Eigen::Isometry3d& T_WB, int threads, int blur) {
  sim::RenderParams rp;
  rp.threads = threads;
  rp.blur_samples = blur;
  sim::CameraRenderer renderer(cam, rp, 1);
  const Eigen::Isometry3d T_WC = sim::CameraRenderer::T_WC(T_WB, cam);
  const Eigen::Isometry3d T_WC_close = T_WC * pose(Eigen::Vector3d(0.02, 0.0, 0.0), 0.01);
  uint64_t frame = 0;
  for (auto _ : state) {
    const sim::GrayImage& im = blur > 1 ? renderer.render(scene, T_WC, T_WC_close, frame) : renderer.render(scene, T_WC, frame);
    benchmark::DoNotOptimize(im.data.data());
    ++frame;
  }
}

// 3 m above the pad's top face, off-centre and yawed.
void landing_view(benchmark::State& state, int threads, int blur) {
  static const sim::Scene scene = landing_scene();
  run(state, down_camera(), scene, pose(Eigen::Vector3d(0.3, -0.2, 3.4), 0.5), threads, blur);
}
void BM_RenderFrame(benchmark::State& state) { landing_view(state, 2, 1); }
void BM_RenderFrameOneThread(benchmark::State& state) { landing_view(state, 1, 1); }
void BM_RenderFrameBlur4(benchmark::State& state) { landing_view(state, 2, 4); }
BENCHMARK(BM_RenderFrame)->Name("BM_RenderFrame/752x480")->UseRealTime()->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrameOneThread)->Name("BM_RenderFrameOneThread/752x480")->UseRealTime()->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrameBlur4)->Name("BM_RenderFrameBlur4/752x480")->UseRealTime()->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

sim::Scene gap_scene() {
  sim::Scene scene;
  sim::add_ground(scene, sim::GroundParams{});
  sim::add_walls(scene, Eigen::Vector2d(-10.0, -8.0), Eigen::Vector2d(10.0, 8.0), 4.0);
  // A gap frame 4 m ahead: a 1.2 x 0.7 m board with the 0.8 x 0.28 m opening, rolled 30°.
  const int tex = scene.add_texture(sim::make_checker_texture(30.0, 220.0));
  sim::TexturedPlane frame;
  Eigen::Matrix3d R;
  R.col(2) = -Eigen::Vector3d::UnitX();  // facing the camera
  R.col(1) = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  frame.T_WP.linear() = R;
  frame.T_WP.translation() = Eigen::Vector3d(4.0, 0.0, 1.5);
  frame.size_m = Eigen::Vector2d(1.2, 0.7);
  frame.hole_m = Eigen::Vector2d(0.8, 0.28);
  frame.texture = tex;
  frame.texture_size_m = Eigen::Vector2d(0.1, 0.1);
  scene.add_plane(frame);
  scene.spheres.push_back(sim::Sphere{Eigen::Vector3d(3.0, 1.0, 1.0), 0.1, 220.0f});
  return scene;
}

void gap_view(benchmark::State& state, int threads) {
  static const sim::Scene scene = gap_scene();
  msg::CameraDescription cam;
  cam.model = msg::CameraDescription::Model::Equidistant;
  cam.fx_px = cam.fy_px = 168.0;
  cam.cx_px = 375.5;
  cam.cy_px = 239.5;
  cam.fov_deg = 180.0;
  run(state, cam, scene, pose(Eigen::Vector3d(0.0, 0.0, 1.5), 0.0), threads, 1);
}
void BM_RenderFrameFisheye(benchmark::State& state) { gap_view(state, 2); }
void BM_RenderFrameFisheyeOneThread(benchmark::State& state) { gap_view(state, 1); }
BENCHMARK(BM_RenderFrameFisheye)->Name("BM_RenderFrameFisheye/752x480")->UseRealTime()->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrameFisheyeOneThread)->Name("BM_RenderFrameFisheyeOneThread/752x480")->UseRealTime()
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

}  // namespace
