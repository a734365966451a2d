// SPDX-License-Identifier: Apache-2.0
// Core executive costs on the real-time path: one channel hand-over (push + pop of a 100-byte
// message, single thread, so this is the queue's own cost without cache-line transfer) and one
// histogram record (done once per task run for execution time and lateness).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/channel.hpp"
#include "core/histogram.hpp"
#include "core/msg/header.hpp"

namespace swiftlet {
namespace {

struct Msg100 {
  msg::Header header;  // 32 bytes
  double payload[8];   // 64 bytes
  int32_t extra;       // 4 bytes -> 100 bytes of data
};
static_assert(sizeof(Msg100) >= 100 && sizeof(Msg100) <= 104);

void BM_ChannelPushPop(benchmark::State& state) {
  Channel<Msg100> ch("bench", 64);
  Msg100 in{};
  Msg100 out{};
  uint64_t seq = 0;
  for (auto _ : state) {
    in.header.seq = seq++;
    benchmark::DoNotOptimize(ch.push(in));
    benchmark::DoNotOptimize(ch.pop(out));
    benchmark::ClobberMemory();
  }
  if (out.header.seq + 1 != seq) state.SkipWithError("lost a message");
}
BENCHMARK(BM_ChannelPushPop);

void BM_HistogramRecord(benchmark::State& state) {
  // Latency-like values (log-normal around ~20 µs) so the bucket index varies as in a run.
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> dist(10.0, 1.0);
  std::vector<int64_t> values(4096);
  for (auto& v : values) v = static_cast<int64_t>(dist(rng));
  Histogram h;
  size_t i = 0;
  for (auto _ : state) {
    h.record(values[i]);
    i = (i + 1) & (values.size() - 1);
  }
  benchmark::DoNotOptimize(h.count());
}
BENCHMARK(BM_HistogramRecord);

}  // namespace
}  // namespace swiftlet
