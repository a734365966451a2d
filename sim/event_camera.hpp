// SPDX-License-Identifier: Apache-2.0
// ESIM-style event-camera emulator (DESIGN §8; Appendix D's sensor): turns renders of the scene
// at times t_k into the events a DVS pixel array would have fired between them.
//
// Per pixel the log intensity L = log(I / 255 + eps) of the 8-bit render is compared with the
// pixel's reference L_ref. Between two accepted renders L is taken as linear in time; each time it
// crosses L_ref + C_on (ON) or L_ref - C_off (OFF) an event fires, stamped at the linearly
// interpolated crossing time, and L_ref moves by +C_on or -C_off, so a change spanning several
// thresholds fires several events in one interval. C_on and C_off are drawn once per pixel
// (normal around the nominal values, floored). A pixel is blind for refractory_s after each event:
// a crossing that falls inside it waits (L_ref is not moved) and fires when the refractory period
// ends if the change is still there, never earlier. Background activity is added as Poisson
// processes per pixel: leak events (ON) and shot noise (random polarity); they obey the refractory
// period and leave L_ref alone (the pixel resets to the level it already held).
//
// Adaptive sampling (ESIM): after each accepted render the emulator proposes the next render time
// dt = lambda C / max |dL/dt| (max over the pixels of the last interval), clamped to
// [dt_min_s, dt_max_s], so that no pixel crosses more than ~lambda thresholds per render. A render
// that shows a pixel changed by more than max_crossings thresholds is refused (Refine) and the
// caller renders at the interval's midpoint instead, down to dt_min_s.
//
// Region of interest: a render may cover only a rectangle or one run of columns per row (the caller promises that no pixel
// outside it changed since the last accepted render; see sim_event_camera_task.hpp for the rule).
// Pixels outside keep their state; noise events still fire everywhere.
//
// Deterministic: one seeded generator draws the thresholds at construction and the noise per
// interval, so the same seed and renders give identical events. No allocation after construction:
// the per-pixel state and the interval's event buffer have fixed sizes; events that do not fit are
// counted in Stats::dropped.
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "core/msg/event.hpp"
#include "sim/render/gray_image.hpp"
#include "sim/render/pixel_rect.hpp"
#include "sim/render/row_spans.hpp"

namespace swiftlet::sim {

// Defaults: thresholds, their spread, refractory period and noise rates are v2e's (Hu, Liu,
// Delbruck, "v2e: From Video Frames to Realistic DVS Events", CVPR-W 2021; its command-line
// defaults pos_thres = neg_thres = 0.2, sigma_thres = 0.03, refractory_period = 0.5 ms,
// leak_rate_hz = 0.01, shot_noise_rate_hz = 0.001, and its 0.01 floor on a pixel's threshold);
// eps is ESIM's log_eps = 0.001 on intensities in [0, 1] (Rebecq, Gehrig, Scaramuzza, "ESIM: an
// Open Event Camera Simulator", CoRL 2018), and lambda its adaptive-sampling factor 0.5.
struct EventCameraParams {
  double c_on = 0.2;             // nominal ON threshold, log intensity
  double c_off = 0.2;            // nominal OFF threshold
  double c_sigma = 0.03;         // per-pixel threshold standard deviation
  double c_min = 0.01;           // floor of a pixel's threshold
  double log_eps = 1e-3;         // L = log(I / 255 + eps)
  double refractory_s = 5e-4;
  double leak_rate_hz = 0.01;    // per pixel, ON
  double shot_rate_hz = 0.001;   // per pixel, either polarity
  double lambda = 0.5;           // thresholds per render the adaptive rate aims at
  double dt_min_s = 1e-4;
  double dt_max_s = 5e-3;
  double max_crossings = 2.0;    // more thresholds than this in one render: refine
  int max_interval_events = 1 << 18;  // event buffer of one interval (3.4 per QVGA pixel)

  template <class V> void visit(V& v) {
    v.num("c_on", c_on, 0.01, 5.0, "nominal ON contrast threshold, log intensity");
    v.num("c_off", c_off, 0.01, 5.0, "nominal OFF contrast threshold, log intensity");
    v.num("c_sigma", c_sigma, 0.0, 1.0, "per-pixel threshold standard deviation, log intensity");
    v.num("c_min", c_min, 1e-3, 1.0, "smallest per-pixel threshold, log intensity");
    v.num("log_eps", log_eps, 1e-6, 1.0, "offset of the log: L = log(I/255 + eps)");
    v.num("refractory_s", refractory_s, 0.0, 0.1, "per-pixel refractory period after an event, s");
    v.num("leak_rate_hz", leak_rate_hz, 0.0, 100.0, "leak (ON) noise events per pixel, Hz");
    v.num("shot_rate_hz", shot_rate_hz, 0.0, 100.0, "shot noise events per pixel (either polarity), Hz");
    v.num("lambda", lambda, 0.05, 10.0, "adaptive sampling: thresholds a pixel may cross per render");
    v.num("dt_min_s", dt_min_s, 1e-6, 1.0, "shortest interval between renders, s");
    v.num("dt_max_s", dt_max_s, 1e-5, 1.0, "longest interval between renders, s");
    v.num("max_crossings", max_crossings, 1.0, 100.0, "thresholds crossed in one render beyond which it is refined");
    v.num("max_interval_events", max_interval_events, 1024, 1 << 24, "event buffer of one render interval");
  }
  template <class R> void valid(R& report) const {
    if (dt_max_s < dt_min_s) report("dt_max_s", "must be >= dt_min_s");
  }
};

class EventCameraEmulator {
 public:
  enum class Verdict { Accepted, Refine };
  struct Stats {
    uint64_t renders = 0;       // accepted
    uint64_t refined = 0;       // refused, re-rendered at the midpoint
    uint64_t events = 0;        // emitted, signal and noise
    uint64_t noise_events = 0;
    uint64_t refractory_held = 0;  // crossings that waited for a refractory period to end
    uint64_t dropped = 0;       // did not fit the interval's buffer
    uint64_t pixels_read = 0;   // region pixels compared over all accepted renders
  };

  EventCameraEmulator(int width, int height, const EventCameraParams& params, uint64_t seed);

  // A render at t_ns (after the last accepted one) whose pixels in `region` are current; the
  // first one must cover the whole image and only sets the references. Accepted: the events of
  // (last, t_ns] are in events(). Refine: nothing changed; render at next_render_ns() instead.
  Verdict add_frame(const GrayImage& image, int64_t t_ns, const PixelRect& region);
  // The same for a region of one run of columns per row (of the sensor's size).
  Verdict add_frame(const GrayImage& image, int64_t t_ns, const RowSpans& region);
  // An interval over which the caller knows nothing changed (nothing rendered): noise only.
  void advance(int64_t t_ns) { add_frame(GrayImage{}, t_ns, PixelRect{}); }

  bool started() const { return started_; }
  int64_t last_render_ns() const { return t_last_ns_; }
  int64_t next_render_ns() const { return t_next_ns_; }
  // The last accepted interval's events in time order (ties by row, column): valid until the next call.
  std::span<const msg::Event> events() const { return {events_.data(), n_events_}; }
  const Stats& stats() const { return stats_; }
  const EventCameraParams& params() const { return params_; }
  // L of each 8-bit value.
  const float* log_lut() const { return log_lut_.data(); }
  int width() const { return width_; }
  int height() const { return height_; }
  // The pixel's drawn thresholds (tests).
  float c_on(int x, int y) const { return c_on_[index(x, y)]; }
  float c_off(int x, int y) const { return c_off_[index(x, y)]; }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x); }
  void emit(int64_t t_ns, int x, int y, int polarity);
  void add_noise(int64_t t0_ns, int64_t t1_ns);
  void add_signal(const GrayImage& image, const RowSpans& region, int64_t t0_ns, int64_t t1_ns);
  void add_signal_run(const uint8_t* row, int y, RowSpans::Run run, int64_t t0_ns, int64_t t1_ns);

  EventCameraParams params_;
  int width_, height_;
  std::mt19937_64 rng_;
  std::array<float, 256> log_lut_{};
  std::vector<float> l_prev_, l_ref_, c_on_, c_off_;
  std::vector<int64_t> t_fire_ns_;  // last event per pixel
  std::vector<msg::Event> events_;
  RowSpans rect_spans_;  // a rectangle's spans (the PixelRect overload)
  size_t n_events_ = 0;
  bool started_ = false;
  int64_t t_last_ns_ = 0, t_next_ns_ = 0;
  int64_t refractory_ns_, dt_min_ns_, dt_max_ns_;
  float c_nominal_;
  float max_rate_ = 0.0f;  // max |dL/dt| of the interval being processed, 1/s
  Stats stats_;
};

}  // namespace swiftlet::sim
