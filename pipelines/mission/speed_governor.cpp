// SPDX-License-Identifier: Apache-2.0
#include "pipelines/mission/speed_governor.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/time.hpp"
#include "pipelines/analysis/latency_model.hpp"

namespace swiftlet::mission {

void SpeedGovernor::add(int64_t t_ns, int64_t latency_ns) {
  if (size_ == kMaxSamples) {  // the oldest goes: the window is in time, the memory fixed
    head_ = (head_ + 1) % kMaxSamples;
    --size_;
  }
  ring_[(head_ + size_) % kMaxSamples] = Sample{t_ns, std::max<int64_t>(0, latency_ns)};
  ++size_;
}

const SpeedGovernor::State& SpeedGovernor::update(int64_t now_ns) {
  const int64_t from_ns = now_ns - s_to_ns(params_.window_s);
  while (size_ > 0 && ring_[head_].t_ns < from_ns) {
    head_ = (head_ + 1) % kMaxSamples;
    --size_;
  }
  state_.samples = size_;
  if (size_ == 0) return state_;  // nothing measured lately: keep the last cap
  for (size_t k = 0; k < size_; ++k) scratch_[k] = ring_[(head_ + k) % kMaxSamples].latency_ns;
  // The nearest-rank quantile: the smallest sample with at least q of the window at or below it.
  const auto rank = static_cast<size_t>(std::ceil(params_.quantile * static_cast<double>(size_)));
  const size_t k = std::clamp<size_t>(rank, 1, size_) - 1;
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<ptrdiff_t>(k),
                   scratch_.begin() + static_cast<ptrdiff_t>(size_));
  state_.latency_q_s = ns_to_s(scratch_[k]);
  state_.tau_s = state_.latency_q_s + params_.sensor_latency_s;
  state_.v_bar_mps = analysis::max_speed_mps({.range_m = params_.range_m, .latency_s = state_.tau_s},
                                             {.accel_mps2 = params_.accel_mps2, .radius_m = params_.radius_m});
  state_.cap_mps = (1.0 - params_.margin) * state_.v_bar_mps;
  return state_;
}

double SpeedGovernor::limit(double speed_mps) const {
  if (!params_.enabled) return speed_mps;
  return std::min(speed_mps, state_.cap_mps);
}

}  // namespace swiftlet::mission
