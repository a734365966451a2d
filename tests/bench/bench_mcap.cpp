// SPDX-License-Identifier: Apache-2.0
// MCAP recorder cost: one 200-byte message appended to the open chunk (amortized over the
// 256 KiB chunks written with write(2) to a temporary file, as the recorder does).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

void BM_McapWrite(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("swiftlet_bench_" + std::to_string(::getpid()) + ".mcap")).string();
  Writer writer;
  std::string error;
  uint16_t channel = 0;
  auto reopen = [&] {
    if (writer.is_open()) writer.close(error);
    std::filesystem::remove(path);
    writer.open(path, Writer::Options{}, error);
    channel = writer.add_channel(writer.add_schema("swiftlet.ImuSample", "jsonschema", "{}"), "/imu", "json");
  };
  reopen();
  Message m;
  m.channel_id = channel;
  m.data.assign(200, 'x');
  uint64_t t = 0;
  for (auto _ : state) {
    m.sequence = static_cast<uint32_t>(t);
    m.log_time_ns = m.publish_time_ns = ++t;
    if (!writer.write(m)) state.SkipWithError("write failed");
    if (writer.bytes_written() > (64u << 20)) {  // keep the temporary file small
      state.PauseTiming();
      reopen();
      state.ResumeTiming();
    }
  }
  writer.close(error);
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 200);
}
BENCHMARK(BM_McapWrite);

}  // namespace
}  // namespace swiftlet::mcap
