// SPDX-License-Identifier: Apache-2.0
// ESIM-style event generation between renders; see event_camera.hpp.
#include "sim/event_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/msg/time.hpp"

namespace swiftlet::sim {

namespace {

// "Never fired": far enough in the past that adding a refractory period cannot overflow.
constexpr int64_t kNever = std::numeric_limits<int64_t>::min() / 4;

}  // namespace

EventCameraEmulator::EventCameraEmulator(int width, int height, const EventCameraParams& params, uint64_t seed)
    : params_(params),
      width_(width),
      height_(height),
      rng_(seed),
      rect_spans_(width, height),
      refractory_ns_(s_to_ns(params.refractory_s)),
      dt_min_ns_(std::max<int64_t>(1, s_to_ns(params.dt_min_s))),
      dt_max_ns_(std::max<int64_t>(1, s_to_ns(std::max(params.dt_min_s, params.dt_max_s)))),
      c_nominal_(static_cast<float>(std::min(params.c_on, params.c_off))) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("EventCameraEmulator: empty image");
  if (params.max_interval_events <= 0) throw std::invalid_argument("EventCameraEmulator: max_interval_events <= 0");
  for (int v = 0; v < 256; ++v) log_lut_[static_cast<size_t>(v)] = static_cast<float>(std::log(v / 255.0 + params.log_eps));
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  l_prev_.assign(n, 0.0f);
  l_ref_.assign(n, 0.0f);
  c_on_.resize(n);
  c_off_.resize(n);
  t_fire_ns_.assign(n, kNever);
  // Threshold mismatch between pixels (fixed-pattern): drawn once, before any noise.
  std::normal_distribution<double> normal(0.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    c_on_[i] = static_cast<float>(std::max(params.c_min, params.c_on + params.c_sigma * normal(rng_)));
    c_off_[i] = static_cast<float>(std::max(params.c_min, params.c_off + params.c_sigma * normal(rng_)));
  }
  events_.resize(static_cast<size_t>(params.max_interval_events));
}

EventCameraEmulator::Verdict EventCameraEmulator::add_frame(const GrayImage& image, int64_t t_ns,
                                                            const PixelRect& region) {
  rect_spans_.clear();
  if (image.width == width_ && image.height == height_) rect_spans_.add(region);
  return add_frame(image, t_ns, rect_spans_);
}

EventCameraEmulator::Verdict EventCameraEmulator::add_frame(const GrayImage& image, int64_t t_ns,
                                                            const RowSpans& region_in) {
  n_events_ = 0;
  if (!started_) {
    // The references start at the first render: a camera switched on fires nothing.
    if (image.width != width_ || image.height != height_) {
      throw std::invalid_argument("EventCameraEmulator: the first render must be a full image of the sensor's size");
    }
    for (int y = 0; y < height_; ++y) {
      const uint8_t* row = image.row(y);
      for (int x = 0; x < width_; ++x) l_prev_[index(x, y)] = l_ref_[index(x, y)] = log_lut_[row[x]];
    }
    started_ = true;
    t_last_ns_ = t_ns;
    t_next_ns_ = t_ns + dt_max_ns_;
    ++stats_.renders;
    return Verdict::Accepted;
  }
  if (t_ns <= t_last_ns_) return Verdict::Accepted;  // nothing new
  const bool has_image = image.width == width_ && image.height == height_;
  if (has_image && (region_in.width() != width_ || region_in.height() != height_)) {
    throw std::invalid_argument("EventCameraEmulator: the region is not of the sensor's size");
  }
  const RowSpans& region = has_image ? region_in : rect_spans_;  // (empty without an image)
  if (!has_image) rect_spans_.clear();
  const PixelRect bounds = region.bounds();

  // The largest change of any pixel since the last render decides refinement and the next step.
  float max_dl = 0.0f;
  for (int y = bounds.y0; y <= bounds.y1; ++y) {
    const uint8_t* row = image.row(y);
    const float* prev = l_prev_.data() + index(0, y);
    for (int k = 0, n = region.runs(y); k < n; ++k) {
      const RowSpans::Run run = region.run(y, k);
      for (int x = run.x0; x <= run.x1; ++x) max_dl = std::max(max_dl, std::abs(log_lut_[row[x]] - prev[x]));
    }
  }
  const int64_t dt_ns = t_ns - t_last_ns_;
  if (max_dl > static_cast<float>(params_.max_crossings) * c_nominal_ && dt_ns / 2 >= dt_min_ns_) {
    t_next_ns_ = t_last_ns_ + dt_ns / 2;
    ++stats_.refined;
    return Verdict::Refine;
  }

  add_noise(t_last_ns_, t_ns);
  add_signal(image, region, t_last_ns_, t_ns);
  std::sort(events_.begin(), events_.begin() + static_cast<ptrdiff_t>(n_events_),
            [](const msg::Event& a, const msg::Event& b) {
              if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
              if (a.y != b.y) return a.y < b.y;
              if (a.x != b.x) return a.x < b.x;
              return a.polarity < b.polarity;
            });
  stats_.pixels_read += static_cast<uint64_t>(region.area());
  ++stats_.renders;

  // ESIM's adaptive step: the fastest pixel crosses lambda thresholds until the next render.
  const double rate = max_dl / ns_to_s(dt_ns);
  int64_t next = dt_max_ns_;
  if (rate > 0.0) next = std::clamp<int64_t>(s_to_ns(params_.lambda * c_nominal_ / rate), dt_min_ns_, dt_max_ns_);
  t_last_ns_ = t_ns;
  t_next_ns_ = t_ns + next;
  return Verdict::Accepted;
}

void EventCameraEmulator::emit(int64_t t_ns, int x, int y, int polarity) {
  if (n_events_ >= events_.size()) {
    ++stats_.dropped;
    return;
  }
  events_[n_events_++] = msg::Event{t_ns, static_cast<uint16_t>(x), static_cast<uint16_t>(y), static_cast<int8_t>(polarity)};
  ++stats_.events;
}

// Background activity over the whole array in (t0, t1]: the superposition of independent
// per-pixel Poisson processes is one Poisson process of the summed rate whose events fall on
// uniformly drawn pixels and times.
void EventCameraEmulator::add_noise(int64_t t0_ns, int64_t t1_ns) {
  const double rate = params_.leak_rate_hz + params_.shot_rate_hz;
  if (rate <= 0.0) return;
  const double dt_s = ns_to_s(t1_ns - t0_ns);
  std::poisson_distribution<int64_t> count(rate * dt_s * width_ * height_);
  const int64_t n = count(rng_);
  std::uniform_int_distribution<int64_t> when(t0_ns + 1, t1_ns);
  std::uniform_int_distribution<int> px(0, width_ * height_ - 1);
  std::uniform_real_distribution<double> kind(0.0, rate);
  for (int64_t k = 0; k < n; ++k) {
    const int64_t t = when(rng_);
    const int i = px(rng_);
    const double u = kind(rng_);
    // Leak fires ON; shot noise either way with equal odds.
    const int polarity = u < params_.leak_rate_hz ? 1 : (u - params_.leak_rate_hz < 0.5 * params_.shot_rate_hz ? 1 : -1);
    int64_t& t_fire = t_fire_ns_[static_cast<size_t>(i)];
    if (std::abs(t - t_fire) < refractory_ns_) continue;  // blind
    emit(t, i % width_, i / width_, polarity);
    ++stats_.noise_events;
    t_fire = std::max(t_fire, t);
  }
}

void EventCameraEmulator::add_signal(const GrayImage& image, const RowSpans& region, int64_t t0_ns, int64_t t1_ns) {
  const PixelRect bounds = region.bounds();
  for (int y = bounds.y0; y <= bounds.y1; ++y) {
    const uint8_t* row = image.row(y);
    for (int k = 0, n = region.runs(y); k < n; ++k) {
      add_signal_run(row, y, region.run(y, k), t0_ns, t1_ns);
    }
  }
}

void EventCameraEmulator::add_signal_run(const uint8_t* row, int y, RowSpans::Run run, int64_t t0_ns, int64_t t1_ns) {
  const double span = static_cast<double>(t1_ns - t0_ns);
  for (int x = run.x0; x <= run.x1; ++x) {
    const size_t i = index(x, y);
    const float l1 = log_lut_[row[x]];
    const float l0 = l_prev_[i];
    l_prev_[i] = l1;
    float ref = l_ref_[i];
    const float con = c_on_[i], coff = c_off_[i];
    if (l1 - ref < con && ref - l1 < coff) continue;  // no threshold reached: the common case
    const float slope = l1 - l0;
    bool held = false;
    for (;;) {
      int polarity = 0;
      float level = 0.0f;
      if (l1 - ref >= con) {
        polarity = 1;
        level = ref + con;
      } else if (ref - l1 >= coff) {
        polarity = -1;
        level = ref - coff;
      } else {
        break;
      }
      // Linear L between the renders; a level already passed before t0 (the reference lagged
      // behind during a refractory period) fires at t0.
      const double frac = slope != 0.0f ? std::clamp(static_cast<double>(level - l0) / slope, 0.0, 1.0) : 0.0;
      int64_t t = t0_ns + std::llround(frac * span);
      const int64_t ready = t_fire_ns_[i] + refractory_ns_;
      if (t < ready) {
        t = ready;
        if (!held) ++stats_.refractory_held;
        held = true;
      }
      if (t > t1_ns) break;  // still blind at the end of the interval: the crossing waits
      emit(t, x, y, polarity);
      t_fire_ns_[i] = t;
      ref = level;
    }
    l_ref_[i] = ref;
  }
}

}  // namespace swiftlet::sim
