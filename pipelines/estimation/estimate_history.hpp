// SPDX-License-Identifier: Apache-2.0
// The last N state estimates, for measurements that must be combined with the estimate at their
// capture time rather than the newest one (a camera frame is 20-50 ms old when it is processed:
// at 5 m/s, 20 ms of staleness is 10 cm). A fixed ring, no allocation.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/msg/state_estimate.hpp"

namespace swiftlet::estimation {

template <size_t N>
class EstimateHistory {
 public:
  void push(const msg::StateEstimate& e) {
    ring_[next_] = e;
    next_ = (next_ + 1) % N;
    size_ = std::min(size_ + 1, N);
  }
  // The newest valid estimate stamped at or before t_ns and at most max_age_ns older; nullptr if
  // there is none.
  const msg::StateEstimate* at(int64_t t_ns, int64_t max_age_ns) const {
    const msg::StateEstimate* best = nullptr;
    for (size_t i = 0; i < size_; ++i) {
      const msg::StateEstimate& e = ring_[i];
      if (!e.valid || e.header.stamp_ns > t_ns || e.header.stamp_ns < t_ns - max_age_ns) continue;
      if (best == nullptr || e.header.stamp_ns > best->header.stamp_ns) best = &e;
    }
    return best;
  }

 private:
  std::array<msg::StateEstimate, N> ring_{};
  size_t next_ = 0;
  size_t size_ = 0;
};

}  // namespace swiftlet::estimation
