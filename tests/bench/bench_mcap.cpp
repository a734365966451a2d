// SPDX-License-Identifier: Apache-2.0
// MCAP recorder cost. BM_McapWrite: one 200-byte message appended to the open chunk (amortized
// over the 256 KiB uncompressed chunks written with write(2) to a temporary file, as the recorder
// does). BM_McapChunk: one whole 256 KiB chunk of real recorded JSON (the messages of the replay
// fixture, tests/replay/hover_takeoff.mcap) appended, compressed (none, zstd at levels 1 and 3,
// lz4) and written with its message indexes; "ratio" is uncompressed records / bytes written.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/mcap/mcap_reader.hpp"
#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

std::string temp_path() {
  return (std::filesystem::temp_directory_path() / ("swiftlet_bench_" + std::to_string(::getpid()) + ".mcap")).string();
}

void BM_McapWrite(benchmark::State& state) {
  const std::string path = temp_path();
  Writer writer;
  std::string error;
  uint16_t channel = 0;
  auto reopen = [&] {
    if (writer.is_open()) writer.close(error);
    std::filesystem::remove(path);
    Writer::Options options;
    options.compression = Compression::None;
    writer.open(path, options, error);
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

const LogContents& fixture() {
  static const LogContents log = [] {
    LogContents l;
    ReadError error;
    read_log(std::string(SWIFTLET_SOURCE_DIR) + "/tests/replay/hover_takeoff.mcap", l, error);
    return l;
  }();
  return log;
}

// range(0): Compression (0 none, 1 zstd, 2 lz4); range(1): compression level (0: default).
void BM_McapChunk(benchmark::State& state) {
  const LogContents& log = fixture();
  if (log.messages.empty()) {
    state.SkipWithError("cannot read tests/replay/hover_takeoff.mcap");
    return;
  }
  const std::string path = temp_path();
  Writer writer;
  std::string error;
  auto reopen = [&] {
    if (writer.is_open()) writer.close(error);
    std::filesystem::remove(path);
    Writer::Options options;
    options.compression = static_cast<Compression>(state.range(0));
    options.compression_level = static_cast<int>(state.range(1));
    writer.open(path, options, error);
    for (const Schema& s : log.schemas) writer.add_schema(s.name, s.encoding, s.data);
    for (const ChannelInfo& c : log.channels) writer.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata);
  };
  reopen();
  size_t next = 0;
  uint64_t records = 0, written = 0;
  for (auto _ : state) {
    const uint64_t before = writer.bytes_written();
    while (writer.bytes_written() == before) {  // until the writer closes the chunk (256 KiB)
      const Message& m = log.messages[next];
      next = (next + 1) % log.messages.size();
      records += 9 + 22 + m.data.size();
      if (!writer.write(m)) {
        state.SkipWithError("write failed");
        break;
      }
    }
    written += writer.bytes_written() - before;
    if (writer.bytes_written() > (64u << 20)) {
      state.PauseTiming();
      reopen();
      state.ResumeTiming();
    }
  }
  writer.close(error);
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<int64_t>(records));
  state.counters["ratio"] = written > 0 ? static_cast<double>(records) / static_cast<double>(written) : 0.0;
}
BENCHMARK(BM_McapChunk)
    ->ArgNames({"codec", "level"})
    ->Args({static_cast<int>(Compression::None), 0})
    ->Args({static_cast<int>(Compression::Zstd), 1})
    ->Args({static_cast<int>(Compression::Zstd), 3})
    ->Args({static_cast<int>(Compression::Lz4), 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swiftlet::mcap
