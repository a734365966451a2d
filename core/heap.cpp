// SPDX-License-Identifier: Apache-2.0
#include "core/heap.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

// glibc's own allocator under its exported internal names: the hook's way to the real heap.
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace swiftlet::heap {

namespace {

constexpr size_t kNone = ~size_t{0};
constexpr size_t kMinAlign = 16;  // what glibc's malloc guarantees on 64-bit targets

// Precedes every arena block; 32 bytes keep the block 16-byte aligned.
struct BlockHeader {
  size_t size;   // bytes asked for
  size_t start;  // offset where the block (with its alignment padding) begins: the top after a pop
  size_t prev;   // header offset of the block below, or kNone
  size_t freed;
};
static_assert(sizeof(BlockHeader) % kMinAlign == 0);

constexpr size_t round_up(size_t n, size_t a) { return (n + a - 1) & ~(a - 1); }

// Every arena's memory, for free() on any thread to find the owner of a pointer without a lock.
// A slot whose arena was destroyed with blocks still live keeps its range (arena == nullptr):
// those blocks' frees are then no-ops, never glibc's free on memory it does not own.
constexpr int kMaxArenas = 16;
struct ArenaSlot {
  std::atomic<uintptr_t> begin{0}, end{0};
  std::atomic<Arena*> arena{nullptr};
  std::atomic<bool> taken{false};
};
ArenaSlot g_slots[kMaxArenas];

// The slot whose range holds p, or nullptr for heap memory.
ArenaSlot* slot_of(const void* p) noexcept {
  const auto a = reinterpret_cast<uintptr_t>(p);
  for (ArenaSlot& s : g_slots) {
    if (a >= s.begin.load(std::memory_order_acquire) && a < s.end.load(std::memory_order_acquire)) return &s;
  }
  return nullptr;
}

std::atomic<bool> g_hook_linked{false};

// Constant-initialized, so reading it never runs a TLS constructor (and never allocates);
// initial-exec: the variable is in the executable's static TLS block.
struct ThreadHeap {
  uint64_t allocations;
  Arena* arena;
  bool trap;
};
__attribute__((tls_model("initial-exec"))) thread_local ThreadHeap tl_heap{0, nullptr, false};

[[noreturn]] void trapped() noexcept {
  static constexpr char kMessage[] = "swiftlet: heap allocation in a trapped task step (SWIFTLET_HEAP_TRAP)\n";
  [[maybe_unused]] const ssize_t n = write(2, kMessage, sizeof kMessage - 1);
  std::abort();
}

}  // namespace

bool counting() noexcept { return g_hook_linked.load(std::memory_order_relaxed); }
uint64_t thread_allocations() noexcept { return tl_heap.allocations; }
void set_thread_trap(bool on) noexcept { tl_heap.trap = on; }

// ---------------------------------------------------------------------------------------------
Arena::Arena(std::string name, size_t bytes) : name_(std::move(name)) {
  const auto page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  capacity_ = round_up(std::max<size_t>(bytes, page), page);
  void* m = mmap(nullptr, capacity_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  base_ = static_cast<unsigned char*>(m);
  // MAP_POPULATE is a hint; writing every page makes them resident for certain.
  for (size_t off = 0; off < capacity_; off += page) base_[off] = 0;
  begin_ = reinterpret_cast<uintptr_t>(base_);
  end_ = begin_ + capacity_;
  top_block_ = kNone;
  for (int i = 0; i < kMaxArenas; ++i) {
    bool expected = false;
    if (g_slots[i].taken.compare_exchange_strong(expected, true)) {
      slot_ = i;
      break;
    }
  }
  if (slot_ < 0) {
    munmap(base_, capacity_);
    throw std::bad_alloc();
  }
  ArenaSlot& slot = g_slots[slot_];
  slot.arena.store(this, std::memory_order_release);
  slot.end.store(end_, std::memory_order_release);
  slot.begin.store(begin_, std::memory_order_release);
}

// Blocks still live (a library's lasting state allocated inside a scope and freed at its own
// teardown, after ours) will be freed later: the memory then stays mapped and its range
// registered, their frees no-ops — one arena leaked for the process's life, not a crash at exit.
Arena::~Arena() {
  ArenaSlot& slot = g_slots[slot_];
  slot.arena.store(nullptr, std::memory_order_release);
  if (live_ != 0) return;
  slot.begin.store(0, std::memory_order_release);
  slot.end.store(0, std::memory_order_release);
  munmap(base_, capacity_);
  slot.taken.store(false, std::memory_order_release);
}

Arena::Stats Arena::stats() const {
  Stats s;
  s.allocations = allocations_.load(std::memory_order_relaxed);
  s.overflows = overflows_.load(std::memory_order_relaxed);
  s.resets = resets_.load(std::memory_order_relaxed);
  s.held_over = held_over_.load(std::memory_order_relaxed);
  s.held_blocks = held_blocks_.load(std::memory_order_relaxed);
  s.high_water_bytes = high_water_.load(std::memory_order_relaxed);
  s.capacity_bytes = capacity_;
  return s;
}

Arena* Arena::owner_of(const void* p) noexcept {
  const ArenaSlot* s = slot_of(p);
  return s != nullptr ? s->arena.load(std::memory_order_acquire) : nullptr;
}

void* Arena::allocate(size_t bytes, size_t alignment) noexcept {
  alignment = std::max(alignment, kMinAlign);
  if ((alignment & (alignment - 1)) != 0 || bytes > capacity_) {
    overflows_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  const size_t user = round_up(top_ + sizeof(BlockHeader), alignment);
  const size_t end = user + round_up(std::max<size_t>(bytes, 1), kMinAlign);
  if (end > capacity_) {
    overflows_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  const size_t header = user - sizeof(BlockHeader);
  *reinterpret_cast<BlockHeader*>(base_ + header) = BlockHeader{bytes, top_, top_block_, 0};
  top_block_ = header;
  top_ = end;
  ++live_;
  allocations_.fetch_add(1, std::memory_order_relaxed);
  if (end > high_water_.load(std::memory_order_relaxed)) high_water_.store(end, std::memory_order_relaxed);
  return base_ + user;
}

void Arena::release(void* p) noexcept {
  auto* h = reinterpret_cast<BlockHeader*>(static_cast<unsigned char*>(p) - sizeof(BlockHeader));
  if (h->freed != 0) return;  // a double free: nothing to give back twice
  h->freed = 1;
  --live_;
  // Pop every freed block from the top, so a frame's memory goes back as its blocks are freed.
  while (top_block_ != kNone) {
    const auto* t = reinterpret_cast<const BlockHeader*>(base_ + top_block_);
    if (t->freed == 0) break;
    top_ = t->start;
    top_block_ = t->prev;
  }
}

bool Arena::resize_in_place(void* p, size_t bytes) noexcept {
  const size_t user = static_cast<size_t>(static_cast<unsigned char*>(p) - base_);
  const size_t header = user - sizeof(BlockHeader);
  if (header != top_block_) return false;
  const size_t end = user + round_up(std::max<size_t>(bytes, 1), kMinAlign);
  if (end > capacity_) return false;
  reinterpret_cast<BlockHeader*>(base_ + header)->size = bytes;
  top_ = end;
  if (end > high_water_.load(std::memory_order_relaxed)) high_water_.store(end, std::memory_order_relaxed);
  return true;
}

size_t Arena::block_size(const void* p) const noexcept {
  return reinterpret_cast<const BlockHeader*>(static_cast<const unsigned char*>(p) - sizeof(BlockHeader))->size;
}

void Arena::begin_scope() noexcept {
  held_blocks_.store(live_, std::memory_order_relaxed);
  if (live_ != 0) {
    held_over_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // Every block is freed, so the top has popped back to the start: a fresh frame.
  top_ = 0;
  top_block_ = kNone;
  resets_.fetch_add(1, std::memory_order_relaxed);
}

ArenaScope::ArenaScope(Arena* arena) noexcept : previous_(tl_heap.arena) {
  if (arena != nullptr) arena->begin_scope();
  tl_heap.arena = arena;
}

ArenaScope::~ArenaScope() { tl_heap.arena = previous_; }

// ---------------------------------------------------------------------------------------------
namespace detail {

void mark_hook_linked() noexcept { g_hook_linked.store(true, std::memory_order_relaxed); }

void* allocate(size_t bytes, size_t alignment) noexcept {
  if (Arena* a = tl_heap.arena) {
    if (void* p = a->allocate(bytes, alignment)) return p;
  }
  if (tl_heap.trap) trapped();
  ++tl_heap.allocations;
  return alignment <= kMinAlign ? __libc_malloc(bytes) : __libc_memalign(alignment, bytes);
}

void* allocate_zeroed(size_t count, size_t size) noexcept {
  size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) return nullptr;
  if (Arena* a = tl_heap.arena) {
    if (void* p = a->allocate(bytes, kMinAlign)) return std::memset(p, 0, bytes);
  }
  if (tl_heap.trap) trapped();
  ++tl_heap.allocations;
  return __libc_calloc(count, size);
}

void* reallocate(void* p, size_t bytes) noexcept {
  if (p == nullptr) return allocate(bytes, 0);
  const ArenaSlot* slot = slot_of(p);
  if (slot == nullptr) {
    // A heap block stays on the heap; glibc may or may not move it, count it as an allocation.
    if (tl_heap.trap) trapped();
    ++tl_heap.allocations;
    return __libc_realloc(p, bytes);
  }
  Arena* owner = slot->arena.load(std::memory_order_acquire);
  if (owner == nullptr) return nullptr;  // a block of a destroyed arena: nothing to grow it from
  if (bytes == 0) {  // glibc's realloc(p, 0) frees and returns a null pointer
    owner->release(p);
    return nullptr;
  }
  if (owner->resize_in_place(p, bytes)) return p;
  void* q = allocate(bytes, 0);
  if (q == nullptr) return nullptr;
  std::memcpy(q, p, std::min(bytes, owner->block_size(p)));
  owner->release(p);
  return q;
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  if (const ArenaSlot* slot = slot_of(p)) {
    if (Arena* a = slot->arena.load(std::memory_order_acquire)) a->release(p);
    return;
  }
  __libc_free(p);
}

}  // namespace detail
}  // namespace swiftlet::heap
