// SPDX-License-Identifier: Apache-2.0
// Replaces glibc's malloc family in the executable that links this object (glibc's manual,
// "Replacing malloc": malloc, free, calloc and realloc, plus the aligned forms so that no block
// is allocated by one allocator and freed by the other). Every call goes to core/heap.cpp, which
// counts heap allocations per thread and serves threads inside an ArenaScope from their arena.
// Not linked into sanitizer or fuzzer builds, whose runtimes replace malloc themselves
// (SWIFTLET_MALLOC_HOOK, CMakeLists.txt). malloc_usable_size is left to glibc: nothing in the
// flight graph calls it, and it must not be given an arena pointer.
#include <cerrno>
#include <cstddef>
#include <cstdint>

#include <unistd.h>

#include "core/heap.hpp"

namespace heap = swiftlet::heap::detail;

namespace {
__attribute__((constructor)) void hook_linked() { heap::mark_hook_linked(); }

constexpr bool power_of_two(size_t a) { return a != 0 && (a & (a - 1)) == 0; }
size_t page_size() { return static_cast<size_t>(sysconf(_SC_PAGESIZE)); }  // allocates nothing
}  // namespace

extern "C" {

void* malloc(size_t bytes) noexcept { return heap::allocate(bytes, 0); }
void free(void* p) noexcept { heap::release(p); }
void* calloc(size_t count, size_t size) noexcept { return heap::allocate_zeroed(count, size); }
void* realloc(void* p, size_t bytes) noexcept { return heap::reallocate(p, bytes); }

void* reallocarray(void* p, size_t count, size_t size) noexcept {
  size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return heap::reallocate(p, bytes);
}

int posix_memalign(void** out, size_t alignment, size_t bytes) noexcept {
  if (!power_of_two(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = heap::allocate(bytes, alignment);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* aligned_alloc(size_t alignment, size_t bytes) noexcept {
  if (!power_of_two(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return heap::allocate(bytes, alignment);
}

void* memalign(size_t alignment, size_t bytes) noexcept {
  return heap::allocate(bytes, power_of_two(alignment) ? alignment : 16);
}
void* valloc(size_t bytes) noexcept { return heap::allocate(bytes, page_size()); }
void* pvalloc(size_t bytes) noexcept {
  const size_t page = page_size();
  return heap::allocate((bytes + page - 1) & ~(page - 1), page);
}

}  // extern "C"
