// SPDX-License-Identifier: Apache-2.0
#include "sim/render/row_pool.hpp"

#include <algorithm>

namespace swiftlet::sim {

RowPool::RowPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

RowPool::~RowPool() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void RowPool::run(int rows, int chunk_rows, Job job, void* context) {
  job_ = job;
  context_ = context;
  rows_.store(rows, std::memory_order_relaxed);
  chunk_.store(std::max(1, chunk_rows), std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  const uint32_t g = generation_.load(std::memory_order_relaxed) + 1;
  claim_.store(static_cast<uint64_t>(g) << 32, std::memory_order_release);
  if (!workers_.empty()) {
    generation_.store(g, std::memory_order_release);
    generation_.notify_all();
  } else {
    generation_.store(g, std::memory_order_relaxed);
  }
  take_chunks(g, 0);
  for (int d = done_.load(std::memory_order_acquire); d < rows; d = done_.load(std::memory_order_acquire)) {
    done_.wait(d, std::memory_order_acquire);
  }
}

void RowPool::take_chunks(uint32_t generation, int thread) {
  for (;;) {
    uint64_t v = claim_.load(std::memory_order_acquire);
    int r0 = 0, r1 = 0;
    for (;;) {
      if (static_cast<uint32_t>(v >> 32) != generation) return;  // that frame is over
      const int rows = rows_.load(std::memory_order_relaxed), chunk = chunk_.load(std::memory_order_relaxed);
      r0 = static_cast<int>(v & 0xffffffffu);
      if (r0 >= rows) return;
      r1 = std::min(rows, r0 + chunk);
      if (claim_.compare_exchange_weak(v, v + static_cast<uint64_t>(r1 - r0), std::memory_order_acq_rel,
                                       std::memory_order_acquire)) {
        break;
      }
    }
    job_(context_, thread, r0, r1);
    const int rows = rows_.load(std::memory_order_relaxed);
    if (done_.fetch_add(r1 - r0, std::memory_order_acq_rel) + (r1 - r0) == rows) done_.notify_all();
  }
}

void RowPool::worker_loop(int thread) {
  uint32_t seen = 0;
  for (;;) {
    generation_.wait(seen, std::memory_order_acquire);
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_relaxed)) return;
    take_chunks(seen, thread);
  }
}

}  // namespace swiftlet::sim
