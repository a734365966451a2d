// SPDX-License-Identifier: Apache-2.0
#include "core/clock.hpp"

#include <ctime>

#include "core/msg/time.hpp"

namespace swiftlet {

int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

int64_t thread_cpu_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

namespace {
std::atomic<int64_t> g_latency_excluded_ns{0};
}  // namespace

int64_t latency_clock_now_ns() { return monotonic_now_ns() - g_latency_excluded_ns.load(std::memory_order_relaxed); }
void exclude_from_latency_clock(int64_t ns) { g_latency_excluded_ns.fetch_add(ns, std::memory_order_relaxed); }

}  // namespace swiftlet
