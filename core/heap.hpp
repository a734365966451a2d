// SPDX-License-Identifier: Apache-2.0
// Heap accounting and per-frame arenas for the real-time path (DESIGN §2, issue 12).
//
// Counting: the executables link core/malloc_hook.cpp, which replaces glibc's malloc family (the
// documented way to replace malloc in glibc; every allocation in the process, operator new and
// the C libraries included, goes through it). Each thread counts the allocations that reached
// the heap; the runtimes read the count around every task step, so each task's steady-state
// allocations land in its TaskStats and the run's summary. Builds without the hook (sanitizers,
// fuzzers: they bring their own malloc) report counting() == false.
//
// Arenas: libapriltag and OpenCV allocate per frame, through malloc, in code we do not own. An
// ArenaScope on a thread routes that thread's allocations into an Arena — locked, pre-faulted
// memory taken once at start-up — with a bump pointer that moves back as the blocks on top are
// freed. The arena is reused from its start only when every block in it has been freed, so a
// block that outlives its frame is never overwritten: it keeps the arena from resetting, the
// arena fills, and later allocations go to the heap again, counted (the allocation test fails
// rather than memory being corrupted). Arena memory must not be freed on another thread.
//
// Written by hand: no Debian package gives a malloc-level arena scoped to one thread.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace swiftlet::heap {

// True when this process's malloc is the hook (the counts below are real, not zeros).
bool counting() noexcept;
// Allocations (malloc, calloc, realloc to a new block, aligned forms) the calling thread has made
// on the heap so far; arena allocations are not heap allocations.
uint64_t thread_allocations() noexcept;

constexpr size_t megabytes(double mb) { return static_cast<size_t>(mb * 1024.0 * 1024.0); }

class Arena {
 public:
  struct Stats {
    uint64_t allocations = 0;  // blocks handed out
    uint64_t overflows = 0;    // requests that did not fit and went to the heap
    uint64_t resets = 0;       // times reused from the start (every block freed)
    // Scopes begun with blocks still live (no reset), and how many were live at the last one:
    // lasting state a library allocated lazily inside a scope (OpenCV's function-local statics),
    // kept at the bottom while every frame's blocks above it come and go.
    uint64_t held_over = 0;
    size_t held_blocks = 0;
    size_t high_water_bytes = 0;
    size_t capacity_bytes = 0;
  };

  // Start-up only: allocates and touches `bytes` (rounded up to pages), so the pages are resident
  // (and locked under mlockall). Throws std::bad_alloc when the memory is not there.
  Arena(std::string name, size_t bytes);
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  const std::string& name() const { return name_; }
  // Counters, safe to read from another thread (relaxed; a summary's snapshot).
  Stats stats() const;
  size_t live_blocks() const { return live_; }

  // The allocator, called by the malloc hook on the thread holding the scope. nullptr when the
  // request does not fit (the caller goes to the heap).
  void* allocate(size_t bytes, size_t alignment) noexcept;
  void release(void* p) noexcept;
  // Grows or shrinks the block in place when it is the top block; false otherwise.
  bool resize_in_place(void* p, size_t bytes) noexcept;
  size_t block_size(const void* p) const noexcept;
  bool owns(const void* p) const noexcept {
    const auto a = reinterpret_cast<uintptr_t>(p);
    return a >= begin_ && a < end_;
  }
  // Arena that owns p among every arena alive (nullptr for heap memory). Lock-free.
  static Arena* owner_of(const void* p) noexcept;

 private:
  friend class ArenaScope;
  void begin_scope() noexcept;

  std::string name_;
  unsigned char* base_ = nullptr;
  uintptr_t begin_ = 0, end_ = 0;
  size_t capacity_ = 0;
  size_t top_ = 0;        // offset of the first free byte
  size_t top_block_ = 0;  // offset of the top block's header, or kNone
  size_t live_ = 0;
  int slot_ = -1;
  std::atomic<uint64_t> allocations_{0}, overflows_{0}, resets_{0}, held_over_{0};
  std::atomic<size_t> high_water_{0}, held_blocks_{0};
};

// While alive, the calling thread's allocations come from `arena` (nested scopes restore the
// outer one; nullptr: from the heap). Begins by reusing the arena from its start when no block in
// it is live.
class ArenaScope {
 public:
  explicit ArenaScope(Arena* arena) noexcept;
  ~ArenaScope();
  ArenaScope(const ArenaScope&) = delete;
  ArenaScope& operator=(const ArenaScope&) = delete;

 private:
  Arena* previous_;
};

// A debugging aid for finding a steady-state allocation: while set on a thread, the thread's next
// heap allocation aborts the process (run under gdb for the stack). The runtimes set it around
// the steps of the task named by the SWIFTLET_HEAP_TRAP environment variable once it is past its
// start-up.
void set_thread_trap(bool on) noexcept;

namespace detail {
// The malloc hook's entry points (core/malloc_hook.cpp defines malloc & co. to call these).
void mark_hook_linked() noexcept;
void* allocate(size_t bytes, size_t alignment) noexcept;
void* allocate_zeroed(size_t count, size_t size) noexcept;
void* reallocate(void* p, size_t bytes) noexcept;
void release(void* p) noexcept;
}  // namespace detail

}  // namespace swiftlet::heap
