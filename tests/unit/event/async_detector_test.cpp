// SPDX-License-Identifier: Apache-2.0
// The asynchronous detector (beyond the thesis) against the windowed one (D.3.1) on the same
// events: fed 1 ms packets of a stream with a ball in it, it must report after every packet what
// the windowed detector reports on that packet's last 10 ms — identically for a still camera, to
// the binning for a turning one, across its reference re-anchorings; without re-anchoring it loses
// what the camera turned towards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "event_scene.hpp"
#include "pipelines/perception/event/async_event_detector.hpp"
#include "pipelines/perception/event/windowed_event_detector.hpp"

namespace {

using namespace swiftlet;
using namespace swiftlet::perception;
using swiftlet::testing::EventScene;
using swiftlet::testing::Sphere;

constexpr int64_t kMs = 1'000'000;

struct Comparison {
  int steps = 0, steps_with_ball = 0, count_mismatches = 0;
  double max_centroid_diff_px = 0.0;
  double sum_centroid_diff_px = 0.0;
  int pairs = 0;
  double max_pixels_rel_diff = 0.0;
  uint64_t reanchors = 0;
};

// Packets of 1 ms from t_first to t_last (ms); the gyro runs from 0 and leads the events by 1 ms.
Comparison compare(const EventScene& s, const std::vector<msg::Event>& events, int t_first_ms, int t_last_ms,
                   const EventDetectorParams& p) {
  const std::vector<msg::ImuSample> imu = s.gyro(0.0, 1e-3 * (t_last_ms + 2));
  AsyncEventDetector async(p, s.camera);
  WindowedEventDetector windowed(p, s.camera);
  Comparison c;
  size_t next_imu = 0, next_event = 0;
  msg::ObstacleDetection a, w;
  for (int ms = t_first_ms; ms <= t_last_ms; ++ms) {
    const int64_t t_hi = ms * kMs;
    while (next_imu < imu.size() && imu[next_imu].header.stamp_ns <= t_hi + kMs) async.add_imu(imu[next_imu++]);
    const size_t begin = next_event;
    while (next_event < events.size() && events[next_event].t_ns <= t_hi) ++next_event;
    async.add_events(std::span<const msg::Event>(events.data() + begin, next_event - begin));
    async.detect(a);
    if (ms < t_first_ms + 10) continue;  // the window is not full yet
    // The windowed detector on exactly the events the asynchronous one holds.
    windowed.detect(std::span<const msg::Event>(events.data(), next_event), imu, w);
    EXPECT_EQ(a.header.stamp_ns, w.header.stamp_ns);
    ++c.steps;
    c.steps_with_ball += w.count > 0 ? 1 : 0;
    if (a.count != w.count) {
      ++c.count_mismatches;
      continue;
    }
    for (uint32_t i = 0; i < w.count; ++i) {
      // Pair each windowed cluster with the nearest asynchronous one.
      double best = 1e9;
      uint32_t bj = 0;
      for (uint32_t j = 0; j < a.count; ++j) {
        const double d = (a.obstacles[j].centroid_px - w.obstacles[i].centroid_px).norm();
        if (d < best) {
          best = d;
          bj = j;
        }
      }
      c.max_centroid_diff_px = std::max(c.max_centroid_diff_px, best);
      c.sum_centroid_diff_px += best;
      ++c.pairs;
      const double np = w.obstacles[i].pixels, na = a.obstacles[bj].pixels;
      c.max_pixels_rel_diff = std::max(c.max_pixels_rel_diff, std::abs(na - np) / np);
    }
  }
  c.reanchors = async.reanchors();
  return c;
}

EventScene ball_scene(const Eigen::Vector3d& omega_C) {
  EventScene s;
  s.omega_C = omega_C;
  s.noise_hz_per_px = 1.0;
  s.spheres.push_back(Sphere{});
  s.spheres[0].radius_m = 0.06;
  s.place_sphere(0, 0.03, Eigen::Vector2d(130, 110), 0.8, Eigen::Vector3d(1.0, 3.0, 0.0));
  return s;
}

TEST(AsyncDetector, EqualsTheWindowedDetectorPacketByPacketForAStillCamera) {
  // Both forms bin in the same frame: the detections must be the same to rounding.
  const EventScene s = ball_scene(Eigen::Vector3d::Zero());
  const Comparison c = compare(s, s.simulate(0.0, 0.035), 1, 35, EventDetectorParams{});
  EXPECT_EQ(c.steps, 25);
  EXPECT_GE(c.steps_with_ball, 24);
  EXPECT_EQ(c.count_mismatches, 0);
  EXPECT_LT(c.max_centroid_diff_px, 1e-6);
  EXPECT_EQ(c.max_pixels_rel_diff, 0.0);
}

TEST(AsyncDetector, AgreesWithTheWindowedDetectorPacketByPacketForATurningCamera) {
  const EventScene s = ball_scene(Eigen::Vector3d(0.5, 5.0, 1.0));
  const Comparison c = compare(s, s.simulate(0.0, 0.045), 1, 45, EventDetectorParams{});
  EXPECT_EQ(c.steps, 35);
  EXPECT_GE(c.steps_with_ball, 30);
  // Same number of obstacles in every packet. The two forms now bin the same warped rays in
  // different frames (the windowed one in the camera at the window's end, the asynchronous one in
  // its reference), so a cluster's pixel set differs at its rim by the quantization, and now and
  // then a rim piece joins the cluster in one form and not in the other: centroids agree within a
  // pixel on average (0.85 px here), 3 px at worst (2.5), pixel counts within 30 % (24 %).
  std::printf("centroid difference mean %.2f px, max %.2f px; pixel count %.0f %%; %llu re-anchorings\n",
              c.sum_centroid_diff_px / c.pairs, c.max_centroid_diff_px, 100.0 * c.max_pixels_rel_diff,
              static_cast<unsigned long long>(c.reanchors));
  EXPECT_EQ(c.count_mismatches, 0);
  EXPECT_LT(c.sum_centroid_diff_px / c.pairs, 1.0);
  EXPECT_LT(c.max_centroid_diff_px, 3.0);
  EXPECT_LT(c.max_pixels_rel_diff, 0.3);
  // 45 ms at 5.1 rad/s is 13°: the reference was re-anchored on the way.
  EXPECT_GE(c.reanchors, 2u);
}

TEST(AsyncDetector, WithoutReanchoringItLosesWhatTheCameraTurnedTo) {
  // The camera has yawed 0.5 rad since the gyro started when the ball, at the image's leading
  // (right) side, is seen: its rays lie off the first reference image.
  EventScene s;
  s.omega_C = Eigen::Vector3d(0.0, 10.0, 0.0);
  s.spheres.push_back(Sphere{});
  s.spheres[0].radius_m = 0.06;
  s.place_sphere(0, 0.06, Eigen::Vector2d(260, 120), 0.8, Eigen::Vector3d(0.0, 4.0, 0.0));
  const std::vector<msg::Event> events = s.simulate(0.045, 0.06);
  EventDetectorParams p;
  const Comparison with = compare(s, events, 46, 60, p);
  EXPECT_GE(with.steps_with_ball, 4);
  EXPECT_EQ(with.count_mismatches, 0);
  EXPECT_LT(with.max_centroid_diff_px, 3.0);
  p.max_reference_drift_deg = 90.0;
  const Comparison without = compare(s, events, 46, 60, p);
  EXPECT_EQ(without.reanchors, 0u);
  EXPECT_EQ(without.count_mismatches, without.steps_with_ball);
}

TEST(AsyncDetector, HundredsOfReanchoringsKeepTheReferenceARotation) {
  // A dodge manoeuvre turns the camera by tens of degrees within a second, so the reference is
  // re-anchored dozens of times per throw. Each one multiplies the gyro samples' attitudes by the
  // current one's inverse: were that a transpose of a matrix off orthonormality by ε, the error
  // would double per re-anchoring and after ~40 of them every event would land off the image.
  const msg::CameraDescription camera = swiftlet::testing::qvga_camera();
  AsyncEventDetector async(EventDetectorParams{}, camera);
  msg::ImuSample imu;
  msg::ObstacleDetection d;
  std::vector<msg::Event> packet;
  for (int k = 0; k <= 4000; ++k) {  // 4 s at 1 kHz, turning at ~5.4 rad/s for the first 3 s
    const int64_t t = k * kMs;
    imu.header.stamp_ns = t;
    imu.omega_B = k < 3000 ? Eigen::Vector3d(1.3, 5.1, 0.7) : Eigen::Vector3d::Zero();
    async.add_imu(imu);
    packet.clear();
    for (int j = 0; j < 20; ++j) {
      packet.push_back(msg::Event{t + j * 40'000, static_cast<uint16_t>(40 + 12 * j), static_cast<uint16_t>(60 + 6 * j), 1});
    }
    async.add_events(packet);
    async.detect(d);
  }
  EXPECT_GT(async.reanchors(), 150u);
  // Still since a second: every event of the window is on the image again.
  EXPECT_EQ(d.events, async.events_in_window());
  EXPECT_GT(d.events, 100u);
}

TEST(AsyncDetector, EvictsWhatLeavesTheWindowAndCountsWhatOverflows) {
  EventScene s;
  s.omega_C = Eigen::Vector3d(0.0, 3.0, 0.0);
  const std::vector<msg::Event> events = s.simulate(0.0, 0.03);
  EventDetectorParams p;
  AsyncEventDetector async(p, s.camera);
  async.add_events(events);
  msg::ObstacleDetection d;
  async.detect(d);
  size_t in_window = 0;
  for (const msg::Event& e : events) in_window += e.t_ns > events.back().t_ns - 10 * kMs ? 1 : 0;
  EXPECT_EQ(async.events_in_window(), in_window);
  p.max_events = 500;
  AsyncEventDetector small(p, s.camera);
  small.add_events(events);
  small.detect(d);
  EXPECT_EQ(small.events_in_window(), 500u);
  // Each early eviction is counted (some of them would have aged out before the end anyway).
  EXPECT_GE(d.events_dropped, in_window - 500);
  EXPECT_LT(d.events_dropped, events.size());
}

}  // namespace
