// SPDX-License-Identifier: Apache-2.0
// Persistent workers that split the rows of an image among threads: created once, woken per
// frame through atomics (futex wait/notify, no mutex, no allocation). Rows are handed out in
// chunks from a shared counter and the calling thread works too, so a worker that the scheduler
// wakes late (the machine is shared) costs nothing: the caller takes its chunks, and only waits
// for chunks a worker has actually claimed. Which thread renders a row never changes its pixels.
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace swiftlet::sim {

class RowPool {
 public:
  // thread: 0 for the caller, 1.. for the workers (an index into per-thread scratch space).
  using Job = void (*)(void* context, int thread, int row_begin, int row_end);

  explicit RowPool(int threads);  // threads >= 1, including the caller
  ~RowPool();
  RowPool(const RowPool&) = delete;
  RowPool& operator=(const RowPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs job over rows [0, rows) in chunks of chunk_rows; returns when every row is done.
  void run(int rows, int chunk_rows, Job job, void* context);

 private:
  void worker_loop(int thread);
  // Claims and runs chunks of frame `generation` until none is left (or the frame is over).
  void take_chunks(uint32_t generation, int thread);

  std::vector<std::thread> workers_;
  std::atomic<uint32_t> generation_{0};  // bumped per frame; workers sleep on it
  std::atomic<uint64_t> claim_{0};       // (generation << 32) | next row: claims are per frame
  std::atomic<int> rows_{0};
  std::atomic<int> chunk_{1};
  std::atomic<int> done_{0};             // rows finished in this frame
  std::atomic<bool> stop_{false};
  // Written before a frame is published and read only after a successful claim of that frame,
  // which cannot end before the claimed chunk is done.
  Job job_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace swiftlet::sim
