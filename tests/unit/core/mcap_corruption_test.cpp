// SPDX-License-Identifier: Apache-2.0
// MCAP readers against damaged files: truncation at every 97th byte (strict fails with an offset,
// streaming recovers exactly the complete chunks before the cut), bit flips inside a chunk (CRC
// mismatch at the chunk's offset; for zstd/lz4 chunks a decompression error or CRC mismatch at
// the chunk's offset), an unknown compression name, and a fuzz pass (one random bit flip and one
// truncation at every offset of a small file: every reader returns cleanly, strict and indexed
// reject all). Truncation and fuzz run on uncompressed, zstd and lz4 logs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/mcap/mcap_compression.hpp"
#include "core/mcap/mcap_reader.hpp"
#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("swiftlet_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string b(static_cast<size_t>(std::max<std::streamoff>(0, in.tellg())), ' ');
  in.seekg(0);
  in.read(b.data(), static_cast<std::streamsize>(b.size()));
  return b;
}

void dump(const std::string& path, const std::string& bytes) {
  // A fresh file, not a truncated one: ext4 flushes truncated-and-rewritten files on close.
  std::filesystem::remove(path);
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

uint64_t le64(const std::string& b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b[at + static_cast<size_t>(i)]);
  return v;
}

// Independent top-level walk (opcode + u64 length) to find where each Chunk record starts/ends.
struct ChunkSpan {
  size_t offset, end;
};
std::vector<ChunkSpan> chunk_spans(const std::string& b) {
  std::vector<ChunkSpan> spans;
  for (size_t pos = 8; pos + 9 <= b.size();) {
    const uint8_t op = static_cast<uint8_t>(b[pos]);
    const size_t end = pos + 9 + le64(b, pos + 1);
    if (op == 0x06) spans.push_back({pos, end});
    if (op == 0x0F) break;  // DataEnd
    pos = end;
  }
  return spans;
}

struct Log {
  std::string bytes;
  std::vector<Message> messages;
  std::vector<size_t> messages_after_chunk;  // cumulative count after chunk i
};

Log make_log(const std::string& path, size_t n, size_t chunk_size, Compression compression = Compression::None) {
  Log log;
  Writer w;
  std::string error;
  Writer::Options options;
  options.chunk_size_bytes = chunk_size;
  options.compression = compression;
  EXPECT_TRUE(w.open(path, options, error)) << error;
  const uint16_t s = w.add_schema("swiftlet.ImuSample", "jsonschema", R"({"type":"object"})");
  const uint16_t a = w.add_channel(s, "/imu", "json");
  const uint16_t c = w.add_channel(s, "/imu2", "json");
  for (size_t i = 0; i < n; ++i) {
    Message m{i % 3 == 0 ? c : a, static_cast<uint32_t>(i), 1000 * i, 1000 * i, R"({"i":)" + std::to_string(i) + "}"};
    const uint64_t before = w.bytes_written();
    EXPECT_TRUE(w.write(m));
    log.messages.push_back(m);
    if (w.bytes_written() != before) log.messages_after_chunk.push_back(log.messages.size());
  }
  EXPECT_TRUE(w.close(error)) << error;
  log.messages_after_chunk.push_back(n);
  log.bytes = slurp(path);
  return log;
}

const Compression kAll[] = {Compression::None, Compression::Zstd, Compression::Lz4};

std::string label(Compression c) { return c == Compression::None ? "none" : std::string(compression_name(c)); }

// Offset of a chunk's stored records: after opcode/length (9), times/size (24), crc (4), the
// compression string (4 + its length) and the records length (8).
size_t records_begin(const ChunkSpan& span, Compression c) {
  return span.offset + 9 + 24 + 4 + 4 + compression_name(c).size() + 8;
}

void truncation_every_97_bytes(Compression compression) {
  const std::string path = temp_path("trunc_src.mcap");
  const std::string cut_path = temp_path("trunc_cut.mcap");
  const Log log = make_log(path, 600, 2048, compression);
  const auto spans = chunk_spans(log.bytes);
  ASSERT_EQ(spans.size(), log.messages_after_chunk.size());
  ASSERT_GT(spans.size(), 5u);
  for (size_t cut = 0; cut < log.bytes.size(); cut += 97) {
    dump(cut_path, log.bytes.substr(0, cut));
    LogContents strict;
    ReadError error;
    EXPECT_FALSE(read_log(cut_path, strict, error)) << "cut " << cut;
    EXPECT_LE(error.offset, cut) << error.what;
    EXPECT_FALSE(error.what.empty());
    EXPECT_FALSE(read_log_indexed(cut_path, strict, error)) << "cut " << cut;

    size_t expected = 0;
    for (size_t i = 0; i < spans.size(); ++i) {
      if (spans[i].end <= cut) expected = log.messages_after_chunk[i];
    }
    ReadError stopped;
    const LogContents streaming = read_log_streaming(cut_path, stopped);
    EXPECT_FALSE(streaming.complete);
    EXPECT_FALSE(stopped.what.empty());
    EXPECT_LE(stopped.offset, cut);
    ASSERT_EQ(streaming.messages.size(), expected) << "cut " << cut << ": " << stopped.what;
    for (size_t i = 0; i < expected; ++i) ASSERT_EQ(streaming.messages[i], log.messages[i]);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(cut_path);
}

TEST(McapCorruption, TruncationEvery97Bytes) {
  for (const Compression compression : kAll) {
    SCOPED_TRACE(label(compression));
    truncation_every_97_bytes(compression);
  }
}

TEST(McapCorruption, BitFlipInChunkIsACrcMismatchAtTheChunk) {
  const std::string path = temp_path("flip_src.mcap");
  const std::string bad_path = temp_path("flip_bad.mcap");
  const Log log = make_log(path, 300, 1024);
  const auto spans = chunk_spans(log.bytes);
  ASSERT_GT(spans.size(), 3u);
  std::mt19937 rng(3);
  for (size_t k = 1; k < spans.size(); k += 2) {
    const ChunkSpan& span = spans[k];
    const size_t begin = records_begin(span, Compression::None);
    std::string bad = log.bytes;
    const size_t at = begin + rng() % (span.end - begin);
    bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
    dump(bad_path, bad);
    LogContents c;
    ReadError error;
    ASSERT_FALSE(read_log(bad_path, c, error));
    EXPECT_NE(error.what.find("chunk CRC mismatch"), std::string::npos) << error.what;
    EXPECT_EQ(error.offset, span.offset);
    ASSERT_FALSE(read_log_indexed(bad_path, c, error));
    EXPECT_EQ(error.offset, span.offset) << error.what;
    ReadError stopped;
    const LogContents streaming = read_log_streaming(bad_path, stopped);
    EXPECT_EQ(stopped.offset, span.offset);
    EXPECT_EQ(streaming.messages.size(), log.messages_after_chunk[k - 1]);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(bad_path);
}

// A damaged zstd or lz4 chunk: a flipped bit in its stored records or its compressed bytes
// replaced by noise is a clean error at the chunk's offset from every reader (a decompression
// error, or a CRC mismatch of what it decompressed to), and streaming keeps the chunks before it.
TEST(McapCorruption, DamagedCompressedChunkIsAnErrorAtTheChunk) {
  for (const Compression compression : {Compression::Zstd, Compression::Lz4}) {
    SCOPED_TRACE(label(compression));
    const std::string path = temp_path("zflip_src.mcap");
    const std::string bad_path = temp_path("zflip_bad.mcap");
    const Log log = make_log(path, 600, 2048, compression);
    const auto spans = chunk_spans(log.bytes);
    ASSERT_GT(spans.size(), 5u);
    std::mt19937 rng(5);
    for (size_t k = 1; k < spans.size(); ++k) {
      const size_t begin = records_begin(spans[k], compression);
      ASSERT_LT(begin, spans[k].end);
      std::string bad = log.bytes;
      if (k % 2 == 0) {
        const size_t at = begin + rng() % (spans[k].end - begin);
        bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
      } else {
        for (size_t i = begin; i < spans[k].end; ++i) bad[i] = static_cast<char>(rng() & 0xFF);
      }
      dump(bad_path, bad);
      LogContents c;
      ReadError error;
      ASSERT_FALSE(read_log(bad_path, c, error)) << "chunk " << k;
      EXPECT_EQ(error.offset, spans[k].offset) << error.what;
      EXPECT_TRUE(error.what.find("do not decompress") != std::string::npos ||
                  error.what.find("chunk CRC mismatch") != std::string::npos)
          << error.what;
      EXPECT_NE(error.what.find("at byte " + std::to_string(spans[k].offset)), std::string::npos) << error.what;
      ASSERT_FALSE(read_log_indexed(bad_path, c, error));
      EXPECT_EQ(error.offset, spans[k].offset) << error.what;
      ReadError stopped;
      const LogContents streaming = read_log_streaming(bad_path, stopped);
      EXPECT_EQ(stopped.offset, spans[k].offset) << stopped.what;
      ASSERT_EQ(streaming.messages.size(), log.messages_after_chunk[k - 1]);
      for (size_t i = 0; i < streaming.messages.size(); ++i) ASSERT_EQ(streaming.messages[i], log.messages[i]);
    }
    std::filesystem::remove(path);
    std::filesystem::remove(bad_path);
  }
}

// A chunk naming a compression the spec does not define (here "zstd" renamed "zsth"): an error at
// the chunk's offset that names it, from every reader.
TEST(McapCorruption, UnknownCompressionIsAnErrorAtTheChunk) {
  const std::string path = temp_path("unknown_src.mcap");
  const std::string bad_path = temp_path("unknown_bad.mcap");
  const Log log = make_log(path, 300, 1024, Compression::Zstd);
  const auto spans = chunk_spans(log.bytes);
  ASSERT_GT(spans.size(), 3u);
  const size_t k = 2;
  std::string bad = log.bytes;
  const size_t name_at = spans[k].offset + 9 + 24 + 4 + 4;
  ASSERT_EQ(bad.substr(name_at, 4), "zstd");
  bad[name_at + 3] = 'h';
  dump(bad_path, bad);
  LogContents c;
  ReadError error;
  ASSERT_FALSE(read_log(bad_path, c, error));
  EXPECT_EQ(error.offset, spans[k].offset);
  EXPECT_NE(error.what.find("unknown compression 'zsth'"), std::string::npos) << error.what;
  EXPECT_NE(error.what.find("at byte " + std::to_string(spans[k].offset)), std::string::npos) << error.what;
  ASSERT_FALSE(read_log_indexed(bad_path, c, error));
  EXPECT_EQ(error.offset, spans[k].offset);
  EXPECT_NE(error.what.find("unknown compression 'zsth'"), std::string::npos) << error.what;
  ReadError stopped;
  const LogContents streaming = read_log_streaming(bad_path, stopped);
  EXPECT_EQ(stopped.offset, spans[k].offset);
  EXPECT_EQ(streaming.messages.size(), log.messages_after_chunk[k - 1]);
  std::filesystem::remove(path);
  std::filesystem::remove(bad_path);
}

// decompress() on its own: garbage, a cut stream, trailing bytes and sizes that do not match
// (including a declared size near 2^64) are errors, never a crash or a huge allocation.
TEST(McapCorruption, DecompressRejectsBadStreamsAndSizes) {
  std::string records;
  for (int i = 0; i < 2000; ++i) records += R"({"seq":)" + std::to_string(i) + R"(,"x":0.125})";
  for (const Compression compression : {Compression::Zstd, Compression::Lz4}) {
    SCOPED_TRACE(label(compression));
    Compressor compressor;
    std::string packed, error;
    ASSERT_TRUE(compressor.compress(compression, 0, records, packed, error)) << error;
    ASSERT_LT(packed.size(), records.size() / 3);
    const auto* p = reinterpret_cast<const uint8_t*>(packed.data());
    std::vector<uint8_t> out;
    ASSERT_TRUE(decompress(compression, p, packed.size(), records.size(), out, error)) << error;
    EXPECT_EQ(std::string(out.begin(), out.end()), records);
    for (const uint64_t wrong : {uint64_t{0}, uint64_t{records.size() - 1}, uint64_t{records.size() + 1},
                                 uint64_t{1} << 40, UINT64_MAX - 1}) {
      EXPECT_FALSE(decompress(compression, p, packed.size(), wrong, out, error)) << wrong;
      EXPECT_FALSE(error.empty());
      EXPECT_TRUE(out.empty());
    }
    EXPECT_FALSE(decompress(compression, p, packed.size() / 2, records.size(), out, error));
    EXPECT_FALSE(decompress(compression, p, 0, records.size(), out, error));
    std::string trailing = packed + "junk";
    EXPECT_FALSE(decompress(compression, reinterpret_cast<const uint8_t*>(trailing.data()), trailing.size(),
                            records.size(), out, error));
    std::mt19937 rng(1);
    std::vector<uint8_t> junk(packed.size());
    for (auto& b : junk) b = static_cast<uint8_t>(rng() & 0xFF);
    EXPECT_FALSE(decompress(compression, junk.data(), junk.size(), records.size(), out, error));
  }
}

void fuzz_every_offset(Compression compression) {
  const std::string path = temp_path("fuzz_src.mcap");
  const std::string bad_path = temp_path("fuzz_bad.mcap");
  const Log log = make_log(path, 24, 200, compression);
  ASSERT_LT(log.bytes.size(), 8000u);
  std::mt19937 rng(11);
  for (size_t at = 0; at < log.bytes.size(); ++at) {
    std::string bad = log.bytes;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
    dump(bad_path, bad);
    LogContents c;
    ReadError error;
    // Every byte is covered by a magic, a CRC or a consistency check, so any flip is detected.
    EXPECT_FALSE(read_log(bad_path, c, error)) << "flip at " << at;
    EXPECT_LE(error.offset, bad.size());
    EXPECT_FALSE(read_log_indexed(bad_path, c, error)) << "flip at " << at;
    ReadError stopped;
    const LogContents s = read_log_streaming(bad_path, stopped);
    EXPECT_LE(s.messages.size(), log.messages.size());

    dump(bad_path, log.bytes.substr(0, at));
    EXPECT_FALSE(read_log(bad_path, c, error)) << "cut at " << at;
    EXPECT_FALSE(read_log_indexed(bad_path, c, error)) << "cut at " << at;
    const LogContents t = read_log_streaming(bad_path, stopped);
    EXPECT_FALSE(t.complete);
  }
  // Random garbage with a valid magic, too.
  for (int trial = 0; trial < 200; ++trial) {
    std::string junk(std::string("\x89MCAP0\r\n", 8));
    const size_t n = rng() % 300;
    for (size_t i = 0; i < n; ++i) junk.push_back(static_cast<char>(rng() & 0xFF));
    dump(bad_path, junk);
    LogContents c;
    ReadError error;
    EXPECT_FALSE(read_log(bad_path, c, error));
    EXPECT_FALSE(read_log_indexed(bad_path, c, error));
    read_log_streaming(bad_path, error);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(bad_path);
}

TEST(McapCorruption, FuzzBitFlipsAndTruncationsAtEveryOffset) {
  for (const Compression compression : kAll) {
    SCOPED_TRACE(label(compression));
    fuzz_every_offset(compression);
  }
}

}  // namespace
}  // namespace swiftlet::mcap
