// SPDX-License-Identifier: Apache-2.0
// The counting malloc hook and the per-frame arena (core/heap.hpp): counts per thread, arena
// blocks popped as they are freed, reuse only when every block is freed, overflow to the heap
// (counted), aligned and zeroed forms, realloc in place on top, and the runtimes' per-task
// steady-state counts. Built without the hook (sanitizer presets), the hook's tests compile out.
#include "core/heap.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/clock.hpp"
#include "core/msg/time.hpp"
#include "core/runtime.hpp"

#if SWIFTLET_MALLOC_HOOK
namespace swiftlet::heap {
namespace {

// Keeps the compiler from pairing and removing a malloc/free it can see through.
void* volatile g_sink = nullptr;
void* fresh(size_t n) {
  void* p = std::malloc(n);
  g_sink = p;
  return p;
}

TEST(Heap, HookIsLinkedAndCountsThisThreadOnly) {
  ASSERT_TRUE(counting());
  const uint64_t before = thread_allocations();
  auto owned = std::make_unique<int>(3);
  void* p = fresh(100);
  EXPECT_EQ(thread_allocations() - before, 2u);
  std::free(p);
  const uint64_t before_thread = thread_allocations();
  uint64_t other = 0;
  std::thread([&other] {
    const uint64_t b = thread_allocations();
    for (int i = 0; i < 1000; ++i) std::free(fresh(10));
    other = thread_allocations() - b;
  }).join();
  EXPECT_EQ(other, 1000u);
  // Starting the thread allocates its state here; its own 1000 allocations are not counted here.
  EXPECT_LT(thread_allocations() - before_thread, 10u);
}

TEST(Heap, ScopeServesTheThreadFromTheArena) {
  Arena arena("test", 1 << 20);
  const uint64_t before = thread_allocations();
  {
    const ArenaScope scope(&arena);
    void* p = fresh(100);
    EXPECT_TRUE(arena.owns(p));
    std::vector<double> v(1000, 1.0);
    EXPECT_TRUE(arena.owns(v.data()));
    v.resize(5000, 2.0);  // realloc through operator new: still the arena
    EXPECT_TRUE(arena.owns(v.data()));
    EXPECT_EQ(v[999], 1.0);
    EXPECT_EQ(v[4999], 2.0);
    std::free(p);
  }
  EXPECT_EQ(thread_allocations(), before) << "allocations in the scope reached the heap";
  EXPECT_EQ(arena.live_blocks(), 0u);
  EXPECT_GE(arena.stats().allocations, 3u);
  void* after = fresh(100);
  EXPECT_FALSE(arena.owns(after)) << "the scope's end must restore the heap";
  std::free(after);
}

TEST(Heap, FreedBlocksPopFromTheTopInAnyOrder) {
  Arena arena("test", 1 << 20);
  const ArenaScope scope(&arena);
  void* a = fresh(64);
  void* b = fresh(64);
  void* c = fresh(64);
  std::free(b);  // under c: nothing pops yet
  void* d = fresh(64);
  EXPECT_GT(d, c);
  std::free(d);
  std::free(c);  // c pops, and b below it
  void* e = fresh(64);
  EXPECT_EQ(e, b) << "b and c should have popped back";
  std::free(e);
  std::free(a);
  EXPECT_EQ(arena.live_blocks(), 0u);
  EXPECT_EQ(fresh(64), a) << "an empty arena starts again at its base";
  std::free(g_sink);
}

TEST(Heap, ReallocOfTheTopBlockGrowsInPlace) {
  Arena arena("test", 1 << 20);
  const ArenaScope scope(&arena);
  auto* p = static_cast<char*>(fresh(16));
  std::memcpy(p, "swiftlet", 9);
  const auto p_at = reinterpret_cast<uintptr_t>(p);  // compared as numbers: p is not used after realloc
  auto* q = static_cast<char*>(std::realloc(p, 4096));
  EXPECT_EQ(reinterpret_cast<uintptr_t>(q), p_at);
  void* r = fresh(16);  // now q is not on top: growing it copies
  const auto q_at = reinterpret_cast<uintptr_t>(q);
  auto* s = static_cast<char*>(std::realloc(q, 8192));
  EXPECT_NE(reinterpret_cast<uintptr_t>(s), q_at);
  EXPECT_TRUE(arena.owns(s));
  EXPECT_STREQ(s, "swiftlet");
  std::free(r);
  std::free(s);
  EXPECT_EQ(arena.live_blocks(), 0u);
}

TEST(Heap, OverflowGoesToTheHeapAndIsCounted) {
  Arena arena("small", 64 * 1024);
  const ArenaScope scope(&arena);
  const uint64_t before = thread_allocations();
  void* big = fresh(1 << 20);
  EXPECT_FALSE(arena.owns(big));
  EXPECT_EQ(thread_allocations() - before, 1u);
  EXPECT_EQ(arena.stats().overflows, 1u);
  std::memset(big, 1, 1 << 20);
  std::free(big);
}

TEST(Heap, ABlockThatOutlivesItsFrameKeepsTheArenaFromReset) {
  Arena arena("test", 1 << 20);
  void* kept = nullptr;
  {
    const ArenaScope frame(&arena);
    kept = fresh(256);
    std::memset(kept, 0xab, 256);
  }
  {
    const ArenaScope frame(&arena);  // kept is live: no reset, new blocks go above it
    void* p = fresh(256);
    std::memset(p, 0, 256);
    EXPECT_GT(p, kept);
    std::free(p);
  }
  EXPECT_EQ(arena.stats().held_over, 1u);
  EXPECT_EQ(static_cast<unsigned char*>(kept)[255], 0xab);
  std::free(kept);  // freed outside any scope: still goes back to its arena
  EXPECT_EQ(arena.live_blocks(), 0u);
  { const ArenaScope frame(&arena); }
  EXPECT_EQ(arena.stats().resets, 2u);  // the first scope and this one began empty
}

TEST(Heap, AlignedAndZeroedFormsComeFromTheArena) {
  Arena arena("test", 1 << 20);
  const ArenaScope scope(&arena);
  void* a = nullptr;
  ASSERT_EQ(posix_memalign(&a, 64, 100), 0);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(a) % 64, 0u);
  EXPECT_TRUE(arena.owns(a));
  void* b = aligned_alloc(256, 512);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b) % 256, 0u);
  EXPECT_TRUE(arena.owns(b));
  std::memset(b, 0xff, 512);
  std::free(b);
  auto* z = static_cast<unsigned char*>(std::calloc(64, 8));  // reuses b's bytes: must be zeroed
  EXPECT_TRUE(arena.owns(z));
  for (int i = 0; i < 512; ++i) ASSERT_EQ(z[i], 0) << i;
  std::free(z);
  std::free(a);
  EXPECT_EQ(arena.live_blocks(), 0u);
}

TEST(Heap, NullScopeUsesTheHeapInsideAnArenaScope) {
  Arena arena("test", 1 << 20);
  const ArenaScope outer(&arena);
  {
    const ArenaScope heap_again(nullptr);
    void* p = fresh(32);
    EXPECT_FALSE(arena.owns(p));
    std::free(p);
  }
  void* q = fresh(32);
  EXPECT_TRUE(arena.owns(q));
  std::free(q);
}

// The runtimes count each task's heap allocations, and only those after its first second.
class AllocatingTask final : public Task {
 public:
  explicit AllocatingTask(int64_t from_ns) : from_ns_(from_ns) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    if (tick.now_ns >= from_ns_) std::free(fresh(8));
  }

 private:
  TaskSpec spec_{.name = "allocating", .trigger = Periodic{10 * kNsPerMs}};
  int64_t from_ns_;
};

TEST(Heap, LockstepRuntimeCountsStartupAndSteadyAllocationsPerTask) {
  const auto run = [](int64_t from_ns) {
    VirtualClock clock;
    LockstepRuntime rt(clock, kNsPerMs);
    AllocatingTask task(from_ns);
    rt.add(task);
    const std::atomic<bool> stop{false};
    rt.run_until(2000 * kNsPerMs, stop);
    return *rt.stats("allocating");
  };
  const TaskStats never = run(1'000'000 * kNsPerMs);
  EXPECT_EQ(never.startup_allocations, 0u);
  EXPECT_EQ(never.allocations, 0u);
  const TaskStats always = run(0);
  EXPECT_EQ(always.startup_allocations, 100u);  // 0 .. 0.99 s every 10 ms
  EXPECT_EQ(always.allocations, 101u);          // 1.0 .. 2.0 s
  const TaskStats late = run(1500 * kNsPerMs);
  EXPECT_EQ(late.startup_allocations, 0u);
  EXPECT_EQ(late.allocations, 51u);
}

}  // namespace
}  // namespace swiftlet::heap
#endif  // SWIFTLET_MALLOC_HOOK
