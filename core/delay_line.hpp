// SPDX-License-Identifier: Apache-2.0
// A fixed-capacity FIFO that hands messages back a set time after their stamp (header.stamp_ns):
// an injected latency (App. C's τ made a knob, `perception.added_latency_s`). Allocated once; a
// push into a full line drops the oldest message, counted — nothing is lost silently.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace swiftlet {

template <class Msg>
class DelayLine {
 public:
  DelayLine(int64_t delay_ns, size_t capacity) : delay_ns_(delay_ns), ring_(capacity > 0 ? capacity : 1) {}

  void push(const Msg& m) {
    if (size_ == ring_.size()) {
      head_ = (head_ + 1) % ring_.size();
      --size_;
      ++dropped_;
    }
    ring_[(head_ + size_) % ring_.size()] = m;
    ++size_;
    ++pushed_;
  }
  // The oldest message whose stamp + delay is at or before now_ns, in stamp order of arrival.
  bool pop_due(int64_t now_ns, Msg& out) {
    if (size_ == 0 || ring_[head_].header.stamp_ns + delay_ns_ > now_ns) return false;
    out = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --size_;
    return true;
  }

  int64_t delay_ns() const { return delay_ns_; }
  size_t size() const { return size_; }
  uint64_t pushed() const { return pushed_; }
  uint64_t dropped() const { return dropped_; }

 private:
  int64_t delay_ns_;
  std::vector<Msg> ring_;
  size_t head_ = 0, size_ = 0;
  uint64_t pushed_ = 0, dropped_ = 0;
};

}  // namespace swiftlet
