// SPDX-License-Identifier: Apache-2.0
// BM_EventCameraStep: one step of the simulated event camera — a full QVGA render (the dodge
// vehicle's 90° mono camera, 1.5 m over the textured ground between walls, a ball in view) and
// the emulator over one 0.5 ms interval while the camera yaws at 1 rad/s (so the texture fires).
// BM_EventCameraThrowSimSecond: the per-sim-second cost of the camera task for a ball thrown at a
// hovering camera (4 m, 8 m/s, the lockstep loop of one second: plant steps excluded), with the
// region-of-interest renders (/roi) and with full renders only (/full). Wall-clock time.
// BM_EventCameraTurnSimSecond: the same for a turning camera (below).
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/msg/event_camera_rig.hpp"
#include "sim/event_camera.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/sim_event_camera_task.hpp"
#include "sim/thrown_objects.hpp"

namespace {

using namespace swiftlet;

sim::Scene dodge_scene() {
  sim::Scene scene;
  sim::add_ground(scene, sim::GroundParams{});
  sim::add_walls(scene, Eigen::Vector2d(-10.0, -8.0), Eigen::Vector2d(10.0, 8.0), 4.0);
  return scene;
}

Eigen::Isometry3d hover_pose(double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
  return T;
}

void BM_EventCameraStep(benchmark::State& state) {
  static const sim::Scene base = dodge_scene();
  sim::Scene scene = base;
  scene.spheres.push_back(sim::Sphere{Eigen::Vector3d(2.5, 0.2, 1.6), 0.1, 60.0f});
  const msg::CameraDescription cam = msg::EventCameraRig{}.mono;
  sim::RenderParams rp;
  rp.noise_sigma_dn = 0.0;
  rp.threads = static_cast<int>(state.range(0));
  sim::CameraRenderer renderer(cam, rp, 1);
  sim::EventCameraParams ep;
  ep.max_crossings = 100.0;  // every render is one interval
  sim::EventCameraEmulator emu(cam.width_px, cam.height_px, ep, 2);
  const sim::PixelRect all = sim::PixelRect::full(cam.width_px, cam.height_px);
  int64_t t = 0;
  uint64_t frame = 0;
  emu.add_frame(renderer.render(scene, sim::CameraRenderer::T_WC(hover_pose(0.0), cam), frame++), t, all);
  uint64_t events = 0;
  for (auto _ : state) {
    t += 500 * kNsPerUs;
    scene.spheres[0].center_W.y() -= 0.004;  // 8 m/s across the view
    const sim::GrayImage& im = renderer.render(scene, sim::CameraRenderer::T_WC(hover_pose(ns_to_s(t)), cam), frame++);
    emu.add_frame(im, t, all);
    events += emu.events().size();
    if (scene.spheres[0].center_W.y() < -2.0) scene.spheres[0].center_W.y() = 2.0;
  }
  state.counters["events_per_step"] = benchmark::Counter(static_cast<double>(events) / state.iterations());
}
BENCHMARK(BM_EventCameraStep)->Name("BM_EventCameraStep/320x240")->Arg(1)->Arg(2)->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

void BM_EventCameraThrowSimSecond(benchmark::State& state, bool roi) {
  static const sim::Scene scene = dodge_scene();
  uint64_t renders = 0, events = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sim::ThrowParams tp;
    tp.count = 1;
    tp.first_s = 0.05;
    tp.speed_mps = 8.0;
    tp.azimuth_spread_deg = 0.0;
    tp.azimuth_deg = 8.0;
    sim::ThrownObjects objects(tp, 3);
    sim::PlantParams pp;
    pp.p0_W = Eigen::Vector3d(0.0, 0.0, 1.5);
    sim::QuadrotorPlant plant(msg::VehicleDescription{}, pp, objects.bodies());
    objects.attach(plant);
    Channel<sim::ThrownObjectsSnapshot> to_camera("objects", 4);
    objects.publish_to(to_camera);
    Channel<msg::StateEstimate> truth("truth", 16);
    Channel<msg::EventPacket> out("events", 8);
    Channel<msg::EventPacket>* outs[1] = {&out};
    sim::EventCameraSimParams ep;
    ep.roi = roi;
    const msg::CameraDescription cams[1] = {msg::EventCameraRig{}.mono};
    sim::SimEventCameraTask task(scene, &to_camera, cams, ep, 5, truth, outs);
    msg::StateEstimate s;
    s.p_WB = Eigen::Vector3d(0.0, 0.0, 1.5);
    s.valid = true;
    msg::EventPacket packet;
    for (int64_t k = 1; k <= 1000; ++k) {
      const int64_t now = k * kNsPerMs;
      plant.step();
      objects.update(plant, now);
      s.header.stamp_ns = now;
      truth.push(s);
      state.ResumeTiming();
      task.step(Tick{now, kNsPerMs, static_cast<uint64_t>(k - 1)});
      while (out.pop(packet)) events += packet.count;
      state.PauseTiming();
    }
    renders += task.stats(0).renders_full + task.stats(0).renders_roi;
    state.ResumeTiming();
  }
  state.counters["renders_per_sim_s"] = benchmark::Counter(static_cast<double>(renders) / state.iterations());
  state.counters["events_per_sim_s"] = benchmark::Counter(static_cast<double>(events) / state.iterations());
}
void BM_EventCameraThrowSimSecondRoi(benchmark::State& state) { BM_EventCameraThrowSimSecond(state, true); }
void BM_EventCameraThrowSimSecondFull(benchmark::State& state) { BM_EventCameraThrowSimSecond(state, false); }
BENCHMARK(BM_EventCameraThrowSimSecondRoi)->Name("BM_EventCameraThrowSimSecond/roi")->UseRealTime()->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EventCameraThrowSimSecondFull)->Name("BM_EventCameraThrowSimSecond/full")->UseRealTime()->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// BM_EventCameraTurnSimSecond: one simulated second of the camera task on a camera turning
// (0.4 rad/s) and rocking over the dodge world's ground under a uniform sky, nothing thrown:
// /partial renders only where the static world can change (the default), /full renders the whole
// frame whenever the static world is rendered (static_max_motion_px = roi_max_motion_px). The
// events are the same (tests/unit/sim/event_camera_test.cpp); the ratio is the saving.
void BM_EventCameraTurnSimSecond(benchmark::State& state, bool partial) {
  sim::Scene scene;
  sim::add_ground(scene, sim::GroundParams{});
  uint64_t events = 0, pixels = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Channel<msg::StateEstimate> truth("truth", 16);
    Channel<msg::EventPacket> out("events", 64);
    Channel<msg::EventPacket>* outs[1] = {&out};
    sim::EventCameraSimParams ep;
    if (!partial) ep.static_max_motion_px = ep.roi_max_motion_px;
    const msg::CameraDescription cams[1] = {msg::EventCameraRig{}.mono};
    sim::SimEventCameraTask task(scene, nullptr, cams, ep, 5, truth, outs);
    msg::StateEstimate s;
    s.valid = true;
    msg::EventPacket packet;
    state.ResumeTiming();
    for (int64_t k = 1; k <= 1000; ++k) {
      const int64_t now = k * kNsPerMs;
      const double t = ns_to_s(now);
      s.header.stamp_ns = now;
      s.p_WB = Eigen::Vector3d(0.02 * t, 0.0, 1.5);
      s.q_WB = Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(0.03 * std::sin(20.0 * t), Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(0.05 * std::sin(13.0 * t), Eigen::Vector3d::UnitX());
      truth.push(s);
      task.step(Tick{now, kNsPerMs, static_cast<uint64_t>(k - 1)});
      while (out.pop(packet)) events += packet.count;
    }
    const auto& st = task.stats(0);
    pixels += st.roi_pixels + st.renders_full * 320u * 240u;
  }
  state.counters["events_per_sim_s"] = benchmark::Counter(static_cast<double>(events) / state.iterations());
  state.counters["px_per_sim_s"] = benchmark::Counter(static_cast<double>(pixels) / state.iterations());
}
void BM_EventCameraTurnSimSecondPartial(benchmark::State& state) { BM_EventCameraTurnSimSecond(state, true); }
void BM_EventCameraTurnSimSecondFull(benchmark::State& state) { BM_EventCameraTurnSimSecond(state, false); }
BENCHMARK(BM_EventCameraTurnSimSecondPartial)->Name("BM_EventCameraTurnSimSecond/partial")->UseRealTime()->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EventCameraTurnSimSecondFull)->Name("BM_EventCameraTurnSimSecond/full")->UseRealTime()->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
