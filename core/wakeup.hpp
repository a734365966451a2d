// SPDX-License-Identifier: Apache-2.0
// Wakes an on-data task when one of its input channels receives data. A futex-backed
// std::atomic wait/notify: producers never block and no mutex is involved.
#pragma once
#include <atomic>
#include <cstdint>

namespace swiftlet {

class Wakeup {
 public:
  void notify() {
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_one();
  }
  uint32_t generation() const { return generation_.load(std::memory_order_acquire); }
  // Blocks until the generation differs from `seen` (or a spurious wake-up).
  void wait(uint32_t seen) const { generation_.wait(seen, std::memory_order_acquire); }

 private:
  std::atomic<uint32_t> generation_{0};
};

}  // namespace swiftlet
