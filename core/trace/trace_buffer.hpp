// SPDX-License-Identifier: Apache-2.0
// Per-track event ring: one producer (the task's thread), one consumer (the trace writer).
// boost::lockfree::spsc_queue allocated once at wiring; a full ring drops the event and counts
// it, it never blocks or allocates.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>

#include <boost/lockfree/spsc_queue.hpp>

#include "core/trace/event.hpp"

namespace swiftlet::trace {

class TraceBuffer {
 public:
  explicit TraceBuffer(size_t capacity) : queue_(capacity), capacity_(capacity) {}
  TraceBuffer(const TraceBuffer&) = delete;
  TraceBuffer& operator=(const TraceBuffer&) = delete;

  // Producer side.
  void push(const Event& e) {
    if (!queue_.push(e)) {
      // Single writer: a plain load/store avoids a locked read-modify-write on the hot path.
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
  }
  // Consumer side: pops up to n events into out, returns how many.
  size_t pop(Event* out, size_t n) { return queue_.pop(out, n); }

  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  size_t capacity() const { return capacity_; }

 private:
  boost::lockfree::spsc_queue<Event> queue_;
  size_t capacity_;
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace swiftlet::trace
