// SPDX-License-Identifier: Apache-2.0
// The ESIM-style emulator (sim/event_camera.hpp) against hand calculations: event times of a
// ball's silhouette vs the analytic crossing of each threshold, per-pixel threshold statistics
// and event counts, the refractory period, background activity rates against Poisson bounds,
// determinism; and the event-camera task: ROI renders give exactly the events of full renders
// for a still camera while rendering far fewer pixels, and partial renders of the static world
// those of full renders for a moving one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <vector>

#include "core/msg/event_camera_rig.hpp"
#include "sim/event_camera.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/sim_event_camera_task.hpp"
#include "sim/thrown_objects.hpp"

namespace swiftlet::sim {
namespace {

EventCameraParams quiet_params() {
  EventCameraParams p;
  p.c_sigma = 0.0;
  p.leak_rate_hz = 0.0;
  p.shot_rate_hz = 0.0;
  p.refractory_s = 0.0;
  return p;
}

GrayImage uniform(int w, int h, uint8_t v) {
  GrayImage im(w, h);
  std::fill(im.data.begin(), im.data.end(), v);
  return im;
}

bool same_events(const std::vector<msg::Event>& a, const std::vector<msg::Event>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const msg::Event& p, const msg::Event& q) {
           return p.t_ns == q.t_ns && p.x == q.x && p.y == q.y && p.polarity == q.polarity;
         });
}

msg::CameraDescription qvga_at_origin() { return msg::qvga_pinhole(90.0, Eigen::Vector3d::Zero()); }

// A dark ball (uniform radiance: ambient 1) flies across a bright background 2 m in front of a
// still camera at 10 m/s. For each pixel the renderer's coverage at its centre is
// c = (r - rho) / fp + 1/2 (rho: distance of the pixel's ray from the ball's centre, fp the pixel's
// footprint at the ball), its radiance c S + (1 - c) B; the k-th OFF event of the leading edge
// fires where log(I) has dropped by k C, the ON events of the trailing edge where it has risen by
// k C from the reference the OFF events left. Each event is compared with that analytic time.
TEST(EventCamera, EventTimesMatchAnalyticThresholdCrossings) {
  const msg::CameraDescription cam = qvga_at_origin();
  const EventCameraParams params = quiet_params();
  const double r = 0.10, depth = 2.0, v = -10.0, y0 = 2.4;  // along y_W: left to right in the image
  const float B = 200.0f, S = 50.0f;
  Scene scene;
  scene.background_dn = B;
  scene.ambient = 1.0f;
  scene.spheres.push_back(Sphere{Eigen::Vector3d(depth, y0, 0.0), r, S});
  RenderParams rp;
  rp.noise_sigma_dn = 0.0;
  rp.threads = 1;
  CameraRenderer renderer(cam, rp, 1);
  EventCameraEmulator emu(cam.width_px, cam.height_px, params, 7);
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(Eigen::Isometry3d::Identity(), cam);
  const auto ball_at = [&](int64_t t) { return Eigen::Vector3d(depth, y0 + v * ns_to_s(t), 0.0); };
  const PixelRect all = PixelRect::full(cam.width_px, cam.height_px);

  std::map<std::pair<int, int>, std::vector<msg::Event>> by_pixel;
  int64_t last_t = -1;
  emu.add_frame(renderer.render(scene, T_WC, 0), 0, all);
  const int64_t t_end = s_to_ns(2.0 * y0 / -v);
  uint64_t frame = 1;
  while (emu.next_render_ns() <= t_end) {
    // Only around the ball (its box at the last render and now: the still camera sees nothing
    // else change), as the event-camera task does; full renders give the same events.
    const int64_t t = emu.next_render_ns();
    bool whole = false;
    const PixelRect roi = sphere_region(cam, T_WC, ball_at(emu.last_render_ns()), r, 4.0, whole)
                              .united(sphere_region(cam, T_WC, ball_at(t), r, 4.0, whole));
    scene.spheres[0].center_W = ball_at(t);
    if (emu.add_frame(renderer.render(scene, T_WC, frame++, roi), t, roi) != EventCameraEmulator::Verdict::Accepted) {
      continue;
    }
    for (const msg::Event& e : emu.events()) {
      ASSERT_GE(e.t_ns, last_t);  // time order, across intervals too
      last_t = e.t_ns;
      by_pixel[{e.x, e.y}].push_back(e);
    }
  }
  ASSERT_GT(by_pixel.size(), 300u);  // the ball's track (~17 px wide) across the image
  EXPECT_GT(emu.stats().refined, 0u);  // entering the view needed refinement

  const float eps = static_cast<float>(params.log_eps);
  const auto L = [&](double c) {
    c = std::clamp(c, 0.0, 1.0);
    return std::log((c * S + (1.0 - c) * B) / 255.0 + eps);
  };
  const Eigen::Matrix3d R_WC = T_WC.linear();
  std::vector<double> err_t;  // |event time - analytic crossing|, s
  double err_l_max = 0.0;     // |L(event time) - threshold level|, log intensity
  for (const auto& [px, events] : by_pixel) {
    const Eigen::Vector3d d_C((px.first - cam.cx_px) / cam.fx_px, (px.second - cam.cy_px) / cam.fy_px, 1.0);
    const Eigen::Vector3d d = R_WC * d_C;
    const auto coverage = [&](int64_t t) {
      const Eigen::Vector3d c = ball_at(t);
      const double tc = c.dot(d) / d.squaredNorm();
      const double rho = (c - tc * d).norm();
      const double fp = tc * d.norm() / cam.fx_px;
      return (r - rho) / fp + 0.5;
    };
    // Closest approach of the ball's centre c0 + u t to this pixel's ray (P projects across it).
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d.normalized() * d.normalized().transpose();
    const Eigen::Vector3d pc0 = P * ball_at(0), pu = P * Eigen::Vector3d(0.0, v, 0.0);
    const int64_t t_star = s_to_ns(-pc0.dot(pu) / pu.squaredNorm());
    const double l_b = L(0.0);
    const auto solve = [&](double target, int64_t lo, int64_t hi, bool leading) {
      for (int it = 0; it < 60 && hi - lo > 1; ++it) {
        const int64_t mid = lo + (hi - lo) / 2;
        const bool before = leading ? L(coverage(mid)) > target : L(coverage(mid)) < target;
        (before ? lo : hi) = mid;
      }
      return lo;
    };
    int k_off = 0, k_on = 0;
    for (const msg::Event& e : events) {
      int64_t t_expect;
      double level;
      if (e.polarity < 0) {
        ASSERT_EQ(k_on, 0) << "OFF after ON at " << px.first << "," << px.second;
        ++k_off;
        level = l_b - k_off * params.c_off;
        t_expect = solve(level, 0, t_star, true);
      } else {
        ++k_on;
        // The last ON event, back at the background level itself, fires where the coverage
        // reaches 0: a kink the linear interpolation cannot place within a render interval.
        if (k_on == k_off) continue;
        level = l_b - (k_off - k_on) * params.c_on;
        t_expect = solve(level, t_star, t_end, false);
      }
      err_t.push_back(std::abs(ns_to_s(e.t_ns - t_expect)));
      err_l_max = std::max(err_l_max, std::abs(L(coverage(e.t_ns)) - level));
    }
    // Back at the background: as many ON as OFF events, but for the last one (it needs the exact
    // background level, which the float sum of thresholds may miss by an ulp).
    EXPECT_TRUE(k_on == k_off || k_on == k_off - 1) << px.first << "," << px.second << ": " << k_off << " OFF, " << k_on << " ON";
  }
  // The edge takes fp / v ~ 1.25 ms to cross a pixel; the events land within a few percent of
  // that. The outliers are the linear interpolation over a kink (the ramp's start, where a render
  // accepted up to max_crossings thresholds at once) or near a pixel's extreme (a threshold
  // barely reached, where L is flat in time): there the time is uncertain but L at the event's
  // time is still close to the threshold level.
  std::sort(err_t.begin(), err_t.end());
  const double mean = std::accumulate(err_t.begin(), err_t.end(), 0.0) / static_cast<double>(err_t.size());
  const double p99 = err_t[err_t.size() * 99 / 100];
  std::printf("%zu events, %llu renders (%llu refined): |dt| mean %.1f us, p99 %.1f us, max %.1f us; |dL| max %.3f\n",
              err_t.size(), static_cast<unsigned long long>(emu.stats().renders),
              static_cast<unsigned long long>(emu.stats().refined), 1e6 * mean, 1e6 * p99, 1e6 * err_t.back(), err_l_max);
  EXPECT_LT(mean, 10e-6);
  EXPECT_LT(p99, 50e-6);
  EXPECT_LT(err_l_max, 0.3 * params.c_off);
}

TEST(EventCamera, ThresholdsScatterAroundNominalAndSetEventCounts) {
  EventCameraParams p = quiet_params();
  p.c_sigma = 0.03;
  p.max_crossings = 100.0;  // one step, no refinement
  p.max_interval_events = 1 << 19;
  const int w = 320, h = 240;
  EventCameraEmulator emu(w, h, p, 11);
  std::vector<double> on, off;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      on.push_back(emu.c_on(x, y));
      off.push_back(emu.c_off(x, y));
    }
  }
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  const auto stdev = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  };
  // 76800 draws: the mean within 5 standard errors (0.03 / sqrt(76800) = 1.1e-4), sigma within 2 %.
  EXPECT_NEAR(mean(on), 0.2, 5.5e-4);
  EXPECT_NEAR(mean(off), 0.2, 5.5e-4);
  EXPECT_NEAR(stdev(on), 0.03, 0.0006);
  EXPECT_NEAR(stdev(off), 0.03, 0.0006);
  EXPECT_GT(std::abs(on[0] - on[1]), 0.0);

  // Doubling the brightness (Delta L = ln 2) fires floor(ln 2 / C_on) events at each pixel.
  emu.add_frame(uniform(w, h, 100), 0, PixelRect::full(w, h));
  emu.add_frame(uniform(w, h, 200), s_to_ns(1e-3), PixelRect::full(w, h));
  std::vector<int> count(static_cast<size_t>(w * h), 0);
  for (const msg::Event& e : emu.events()) {
    ASSERT_EQ(e.polarity, 1);
    ++count[static_cast<size_t>(e.y) * w + e.x];
  }
  const double dl = std::log(200.0 / 255.0 + p.log_eps) - std::log(100.0 / 255.0 + p.log_eps);
  int checked = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double q = dl / emu.c_on(x, y);
      if (std::abs(q - std::round(q)) < 1e-4) continue;  // float rounding could go either way
      ASSERT_EQ(count[static_cast<size_t>(y) * w + x], static_cast<int>(std::floor(q))) << x << "," << y << " c " << emu.c_on(x, y) << " q " << q << " n " << emu.events().size() << " dropped " << emu.stats().dropped;
      ++checked;
    }
  }
  EXPECT_GT(checked, w * h * 9 / 10);
}

TEST(EventCamera, RefractoryPeriodIsRespected) {
  EventCameraParams p = quiet_params();
  p.refractory_s = 5e-4;
  const int w = 64, h = 48;
  EventCameraEmulator emu(w, h, p, 3);
  // A step of ln 4 = 6.9 thresholds within 0.1 ms: the crossings queue behind the refractory
  // period and fire 0.5 ms apart as later renders show the change still there.
  emu.add_frame(uniform(w, h, 50), 0, PixelRect::full(w, h));
  int64_t t = s_to_ns(1e-3);
  std::vector<std::vector<int64_t>> times(static_cast<size_t>(w * h));
  int64_t last = -1;
  for (int k = 0; k < 200; ++k, t += s_to_ns(1e-4)) {
    if (emu.add_frame(uniform(w, h, 200), t, PixelRect::full(w, h)) == EventCameraEmulator::Verdict::Refine) {
      t = emu.next_render_ns() - s_to_ns(1e-4);
      continue;
    }
    for (const msg::Event& e : emu.events()) {
      ASSERT_GE(e.t_ns, last);
      last = e.t_ns;
      times[static_cast<size_t>(e.y) * w + e.x].push_back(e.t_ns);
    }
  }
  const int expected = static_cast<int>(std::floor(std::log((200.0 / 255 + p.log_eps) / (50.0 / 255 + p.log_eps)) / 0.2));
  for (const auto& ts : times) {
    ASSERT_EQ(static_cast<int>(ts.size()), expected);
    for (size_t i = 1; i < ts.size(); ++i) EXPECT_GE(ts[i] - ts[i - 1], s_to_ns(p.refractory_s));
  }
  EXPECT_GT(emu.stats().refractory_held, 0u);
}

// A still scene for 200 s: leak (ON, 0.01 Hz) and shot noise (0.001 Hz, either polarity) per
// pixel of a QVGA array: ON ~ Poisson(N (0.01 + 0.0005) T), OFF ~ Poisson(N 0.0005 T); within 4
// standard deviations. Noise events spread over all pixels and over time.
TEST(EventCamera, BackgroundActivityHasItsPoissonRates) {
  EventCameraParams p;
  const int w = 320, h = 240;
  EventCameraEmulator emu(w, h, p, 5);
  emu.add_frame(uniform(w, h, 120), 0, PixelRect::full(w, h));
  const double T = 200.0;
  uint64_t n_on = 0, n_off = 0, first_half = 0;
  std::vector<int> per_row(h, 0);
  for (int64_t t = s_to_ns(p.dt_max_s); t <= s_to_ns(T); t += s_to_ns(p.dt_max_s)) {
    emu.advance(t);
    for (const msg::Event& e : emu.events()) {
      (e.polarity > 0 ? n_on : n_off)++;
      first_half += e.t_ns <= s_to_ns(T / 2) ? 1 : 0;
      ++per_row[e.y];
    }
  }
  const double N = w * h;
  const double mean_on = N * (p.leak_rate_hz + 0.5 * p.shot_rate_hz) * T, mean_off = N * 0.5 * p.shot_rate_hz * T;
  EXPECT_NEAR(static_cast<double>(n_on), mean_on, 4.0 * std::sqrt(mean_on));
  EXPECT_NEAR(static_cast<double>(n_off), mean_off, 4.0 * std::sqrt(mean_off));
  const double total = static_cast<double>(n_on + n_off);
  EXPECT_NEAR(static_cast<double>(first_half), total / 2, 4.0 * std::sqrt(total / 4));
  const double row_mean = total / h;
  EXPECT_NEAR(*std::max_element(per_row.begin(), per_row.end()), row_mean, 6.0 * std::sqrt(row_mean));
  EXPECT_EQ(emu.stats().noise_events, n_on + n_off);
}

TEST(EventCamera, SameSeedSameEventsOtherSeedOthers) {
  const auto run = [](uint64_t seed) {
    EventCameraParams p;
    p.max_crossings = 100.0;  // renders every 0.5 ms whatever they show
    EventCameraEmulator emu(80, 60, p, seed);
    std::vector<msg::Event> out;
    emu.add_frame(uniform(80, 60, 90), 0, PixelRect::full(80, 60));
    for (int k = 1; k <= 400; ++k) {
      GrayImage im = uniform(80, 60, 90);
      for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) im.row(y)[x] = static_cast<uint8_t>(90 + 60 * std::sin(0.05 * k + 0.1 * x));
      if (emu.add_frame(im, s_to_ns(5e-4 * k), PixelRect::full(80, 60)) == EventCameraEmulator::Verdict::Accepted) {
        for (const msg::Event& e : emu.events()) out.push_back(e);
      }
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(same_events(a, b));
  EXPECT_FALSE(same_events(a, c));
}

// The ROI rule's sphere box: holds the rendered ball, is empty behind the camera and the whole
// image when the ball straddles the image plane.
TEST(SimEventCameraTask, SphereRegionBoundsTheRenderedBall) {
  const msg::CameraDescription cam = qvga_at_origin();
  const Eigen::Isometry3d T_WC = CameraRenderer::T_WC(Eigen::Isometry3d::Identity(), cam);
  Scene scene;
  scene.background_dn = 200.0f;
  const Eigen::Vector3d c_W(1.5, 0.4, -0.3);
  scene.spheres.push_back(Sphere{c_W, 0.1, 50.0f});
  RenderParams rp;
  rp.noise_sigma_dn = 0.0;
  CameraRenderer renderer(cam, rp, 1);
  const GrayImage& im = renderer.render(scene, T_WC, 0);
  bool whole = true;
  const PixelRect box = sphere_region(cam, T_WC, c_W, 0.1, 0.0, whole);
  EXPECT_FALSE(whole);
  int inside = 0;
  const PixelRect grown{box.x0 - 1, box.y0 - 1, box.x1 + 1, box.y1 + 1};
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (im.at(x, y) == 200) continue;
      ASSERT_TRUE(grown.contains(x, y)) << x << "," << y;
      ++inside;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_LT(box.area(), 2.5 * inside);  // tight: the ball's disc is pi/4 of its square
  EXPECT_TRUE(sphere_region(cam, T_WC, Eigen::Vector3d(-2.0, 0.0, 0.0), 0.1, 4.0, whole).empty());
  EXPECT_FALSE(whole);
  EXPECT_EQ(sphere_region(cam, T_WC, Eigen::Vector3d(0.05, 0.0, 0.0), 0.1, 4.0, whole), PixelRect::full(320, 240));
  EXPECT_TRUE(whole);
}

// The event-camera task on a still camera 1.5 m above a textured ground, a ball thrown at it from
// 4 m: ROI rendering yields exactly the events of full rendering.
struct ThrowRun {
  std::vector<msg::Event> events;
  SimEventCameraTask::Stats stats;
  EventCameraEmulator::Stats emu;
};

ThrowRun run_throw(bool roi, bool stereo = false, std::vector<msg::Event>* bottom = nullptr) {
  msg::VehicleDescription vehicle;
  PlantParams pp;
  pp.p0_W = Eigen::Vector3d(0.0, 0.0, 1.5);
  ThrowParams tp;
  tp.count = 1;
  tp.first_s = 0.05;
  tp.speed_mps = 8.0;
  tp.azimuth_spread_deg = 0.0;
  tp.azimuth_deg = 8.0;  // slightly off the optical axis: the ball crosses part of the image
  ThrownObjects objects(tp, 9);
  QuadrotorPlant plant(vehicle, pp, objects.bodies());
  objects.attach(plant);
  Channel<ThrownObjectsSnapshot> to_camera("objects", 4);
  objects.publish_to(to_camera);
  Scene scene;
  add_ground(scene, GroundParams{});
  Channel<msg::StateEstimate> truth("truth", 16);
  Channel<msg::EventPacket> out("events", 128), out_bottom("events_bottom", 128);
  Channel<msg::EventPacket>* outs[2] = {&out, &out_bottom};
  EventCameraSimParams ep;
  ep.roi = roi;
  ep.stereo = stereo;
  const std::vector<msg::CameraDescription> cams = event_cameras(msg::EventCameraRig{}, ep.stereo);
  SimEventCameraTask task(scene, &to_camera, cams, ep, 21, truth, std::span(outs, cams.size()));
  msg::StateEstimate s;
  s.p_WB = Eigen::Vector3d(0.0, 0.0, 1.5);  // the camera hovers exactly still
  s.valid = true;
  ThrowRun run;
  msg::EventPacket packet;
  for (int64_t k = 1; k <= 450; ++k) {  // until the ball is ~0.8 m away
    const int64_t now = k * kNsPerMs;
    plant.step();
    objects.update(plant, now);
    s.header.stamp_ns = now;
    truth.push(s);
    task.step(Tick{now, kNsPerMs, static_cast<uint64_t>(k - 1)});
    while (out.pop(packet)) {
      EXPECT_LE(packet.count, msg::EventPacket::kCapacity);
      EXPECT_EQ(packet.camera, 0);
      EXPECT_EQ(packet.header.stamp_ns, packet.events[packet.count - 1].t_ns);
      run.events.insert(run.events.end(), packet.events.begin(), packet.events.begin() + packet.count);
    }
    while (out_bottom.pop(packet)) {
      EXPECT_EQ(packet.camera, 1);
      if (bottom != nullptr) bottom->insert(bottom->end(), packet.events.begin(), packet.events.begin() + packet.count);
    }
  }
  run.stats = task.stats(0);
  run.emu = task.emulator(0).stats();
  return run;
}

TEST(SimEventCameraTask, RoiRenderingGivesTheEventsOfFullRendering) {
  const ThrowRun full = run_throw(false), roi = run_throw(true);
  ASSERT_GT(full.events.size(), 2000u);
  ASSERT_EQ(full.events.size(), roi.events.size());
  EXPECT_TRUE(same_events(full.events, roi.events));
  std::printf("full: %llu full renders; roi: %llu full, %llu roi (%.0f px each), %llu skipped; %zu events, %llu packets, %llu dropped\n",
              static_cast<unsigned long long>(full.stats.renders_full), static_cast<unsigned long long>(roi.stats.renders_full),
              static_cast<unsigned long long>(roi.stats.renders_roi),
              static_cast<double>(roi.stats.roi_pixels) / std::max<uint64_t>(1, roi.stats.renders_roi),
              static_cast<unsigned long long>(roi.stats.renders_skipped), roi.events.size(),
              static_cast<unsigned long long>(roi.stats.packets), static_cast<unsigned long long>(roi.stats.packets_dropped));
  for (size_t i = 1; i < roi.events.size(); ++i) ASSERT_GE(roi.events[i].t_ns, roi.events[i - 1].t_ns);
  EXPECT_EQ(full.emu.renders, roi.emu.renders);
  EXPECT_EQ(roi.stats.packets_dropped, 0u);
  EXPECT_GT(roi.stats.renders_roi, 100u);
  EXPECT_GT(roi.stats.renders_skipped, 0u);
  // Far fewer pixels rendered: the ROI covers the ball, not the image.
  const double full_px = static_cast<double>(full.stats.renders_full) * 320 * 240;
  const double roi_px = static_cast<double>(roi.stats.roi_pixels) + static_cast<double>(roi.stats.renders_full) * 320 * 240;
  EXPECT_LT(roi_px, 0.25 * full_px);
  RecordProperty("full_renders", std::to_string(full.stats.renders_full));
  RecordProperty("roi_renders", std::to_string(roi.stats.renders_roi));
}

// The vertical stereo pair (D.3.3): both cameras see the ball; the bottom one, 15 cm lower, sees
// it higher in its image by the disparity f B / Z (~9 px at 3 m with f = 191 px).
TEST(SimEventCameraTask, StereoPairTagsItsCamerasAndSeesVerticalDisparity) {
  std::vector<msg::Event> bottom;
  const ThrowRun top = run_throw(true, true, &bottom);
  ASSERT_GT(top.events.size(), 1000u);
  ASSERT_GT(bottom.size(), 1000u);
  // While the ball is 2.5-4 m away (the first ~0.2 s of its flight).
  const auto mean_y = [](const std::vector<msg::Event>& ev) {
    double s = 0.0;
    int n = 0;
    for (const msg::Event& e : ev) {
      if (e.t_ns < s_to_ns(0.06) || e.t_ns > s_to_ns(0.25)) continue;
      s += e.y;
      ++n;
    }
    return s / std::max(n, 1);
  };
  const double disparity = mean_y(top.events) - mean_y(bottom);
  EXPECT_GT(disparity, 6.0);
  EXPECT_LT(disparity, 14.0);
}

// A camera turning and rocking over a textured ground under a uniform sky, nothing thrown: the
// partial renders of where the static world can change (StaticChangeMap) give exactly the events
// of full renders under the same rule for when the static world is rendered, with far fewer
// pixels rendered; the sky is never re-rendered.
struct TurnRun {
  std::vector<msg::Event> events;
  SimEventCameraTask::Stats stats;
};

TurnRun run_turning(double static_max_motion_px) {
  Scene scene;
  add_ground(scene, GroundParams{});
  Channel<msg::StateEstimate> truth("truth", 16);
  Channel<msg::EventPacket> out("events", 256);
  Channel<msg::EventPacket>* outs[1] = {&out};
  EventCameraSimParams ep;
  ep.static_max_motion_px = static_max_motion_px;
  const msg::CameraDescription cams[1] = {msg::EventCameraRig{}.mono};
  SimEventCameraTask task(scene, nullptr, cams, ep, 5, truth, outs);
  msg::StateEstimate s;
  s.valid = true;
  TurnRun run;
  msg::EventPacket packet;
  for (int64_t k = 1; k <= 300; ++k) {
    const int64_t now = k * kNsPerMs;
    const double t = ns_to_s(now);
    s.header.stamp_ns = now;
    s.p_WB = Eigen::Vector3d(0.02 * t, 0.0, 1.5);
    s.q_WB = Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(0.03 * std::sin(20.0 * t), Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(0.05 * std::sin(13.0 * t), Eigen::Vector3d::UnitX());
    truth.push(s);
    task.step(Tick{now, kNsPerMs, static_cast<uint64_t>(k - 1)});
    while (out.pop(packet)) run.events.insert(run.events.end(), packet.events.begin(), packet.events.begin() + packet.count);
  }
  run.stats = task.stats(0);
  return run;
}

TEST(SimEventCameraTask, PartialRendersOfAMovingCameraGiveTheEventsOfFullRenders) {
  const EventCameraSimParams defaults;
  const TurnRun full = run_turning(defaults.roi_max_motion_px), partial = run_turning(defaults.static_max_motion_px);
  ASSERT_GT(full.events.size(), 20000u);
  EXPECT_EQ(full.stats.renders_roi, 0u);
  EXPECT_GT(partial.stats.renders_roi, 3 * partial.stats.renders_full);
  EXPECT_EQ(full.events.size(), partial.events.size());
  EXPECT_TRUE(same_events(full.events, partial.events));
  // The sky (the upper part of the image, above the horizon at every pose flown) is left out.
  const double px_full = static_cast<double>(full.stats.renders_full) * 320 * 240;
  const double px_partial = static_cast<double>(partial.stats.roi_pixels) + static_cast<double>(partial.stats.renders_full) * 320 * 240;
  std::printf("full: %llu renders; partial: %llu full + %llu partial (%.0f px each); %zu events\n",
              static_cast<unsigned long long>(full.stats.renders_full),
              static_cast<unsigned long long>(partial.stats.renders_full),
              static_cast<unsigned long long>(partial.stats.renders_roi),
              static_cast<double>(partial.stats.roi_pixels) / std::max<uint64_t>(1, partial.stats.renders_roi),
              partial.events.size());
  EXPECT_LT(px_partial, 0.75 * px_full);
}

}  // namespace
}  // namespace swiftlet::sim
