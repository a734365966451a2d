// SPDX-License-Identifier: Apache-2.0
// MCAP writer/reader round trip: several schemas and channels, 10k messages over many chunks,
// uncompressed, zstd and lz4; strict, indexed and streaming reads must return what was written,
// Statistics must count it, and every chunk must be stored with the compression asked for.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/mcap/mcap_reader.hpp"
#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("swiftlet_" + std::to_string(::getpid()) + "_" + name)).string();
}

struct Written {
  std::vector<Schema> schemas;
  std::vector<ChannelInfo> channels;
  std::vector<Message> messages;
  size_t chunks = 0;
};

Written write_log(const std::string& path, size_t n_messages, size_t chunk_size, Compression compression,
                  int level = 0) {
  Written w;
  Writer writer;
  std::string error;
  Writer::Options options;
  options.profile = "x-swiftlet";
  options.chunk_size_bytes = chunk_size;
  options.compression = compression;
  options.compression_level = level;
  EXPECT_TRUE(writer.open(path, options, error)) << error;
  const char* names[] = {"swiftlet.ImuSample", "swiftlet.StateEstimate", "swiftlet.Reference"};
  for (const char* name : names) {
    const std::string data = std::string(R"({"type":"object","title":")") + name + "\"}";
    const uint16_t id = writer.add_schema(name, "jsonschema", data);
    w.schemas.push_back(Schema{id, name, "jsonschema", data});
  }
  const char* topics[] = {"/imu", "/estimate", "/reference", "/pose", "/motors"};
  for (size_t i = 0; i < 5; ++i) {
    const uint16_t schema_id = static_cast<uint16_t>(1 + i % 3);
    std::map<std::string, std::string> metadata;
    if (i == 0) metadata = {{"rate_hz", "1000"}, {"frame", "B"}};
    const uint16_t id = writer.add_channel(schema_id, topics[i], "json", metadata);
    w.channels.push_back(ChannelInfo{id, schema_id, topics[i], "json", metadata});
  }
  std::mt19937 rng(7);
  for (size_t i = 0; i < n_messages; ++i) {
    Message m;
    m.channel_id = static_cast<uint16_t>(rng() % 5);
    m.sequence = static_cast<uint32_t>(i);
    m.log_time_ns = 1'000'000ull * i + rng() % 1000;
    m.publish_time_ns = m.log_time_ns - 10;
    m.data = R"({"seq":)" + std::to_string(i) + R"(,"v":)" + std::string(rng() % 64, 'x') + "}";
    const uint64_t before = writer.bytes_written();
    EXPECT_TRUE(writer.write(m));
    if (writer.bytes_written() != before) ++w.chunks;
    w.messages.push_back(std::move(m));
  }
  EXPECT_EQ(writer.message_count(), n_messages);
  EXPECT_TRUE(writer.close(error)) << error;
  if (n_messages > 0) ++w.chunks;  // close() writes the last, partial chunk
  return w;
}

std::string compression_label(const ::testing::TestParamInfo<Compression>& info) {
  return info.param == Compression::None ? "none" : std::string(compression_name(info.param));
}

class McapRoundTripCompressed : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTripCompressed, StrictIndexedAndStreamingReturnWhatWasWritten) {
  const std::string path = temp_path("roundtrip_" + compression_label({GetParam(), 0}) + ".mcap");
  const Written w = write_log(path, 10000, 32 * 1024, GetParam());
  ASSERT_GT(w.chunks, 5u);

  LogContents strict, indexed;
  ReadError error;
  ASSERT_TRUE(read_log(path, strict, error)) << error.what << " @" << error.offset;
  ASSERT_TRUE(read_log_indexed(path, indexed, error)) << error.what << " @" << error.offset;
  const LogContents streaming = read_log_streaming(path, error);
  EXPECT_TRUE(error.what.empty()) << error.what;

  const LogContents* all[] = {&strict, &indexed, &streaming};
  for (const LogContents* c : all) {
    EXPECT_TRUE(c->complete);
    EXPECT_EQ(c->schemas, w.schemas);
    EXPECT_EQ(c->channels, w.channels);
    ASSERT_EQ(c->messages.size(), w.messages.size());
    EXPECT_TRUE(c->messages == w.messages);
    EXPECT_TRUE(c->statistics.present);
    EXPECT_EQ(c->statistics.message_count, 10000u);
    EXPECT_EQ(c->statistics.chunk_count, w.chunks);
    const std::map<std::string, uint32_t> by_compression{{std::string(compression_name(GetParam())), w.chunks}};
    EXPECT_EQ(c->chunk_compression, by_compression);
  }
  std::map<uint16_t, uint64_t> counts;
  for (const auto& m : w.messages) ++counts[m.channel_id];
  EXPECT_EQ(strict.statistics.channel_message_counts, counts);
  EXPECT_EQ(indexed.statistics.channel_message_counts, counts);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Codecs, McapRoundTripCompressed,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4), compression_label);

TEST(McapRoundTrip, DefaultIsZstdAndOtherLevelsRoundTrip) {
  EXPECT_EQ(Writer::Options{}.compression, Compression::Zstd);
  const struct {
    Compression compression;
    int level;
  } cases[] = {{Compression::Zstd, 9}, {Compression::Zstd, -5}, {Compression::Lz4, 9}};  // lz4 9: HC
  for (const auto& k : cases) {
    const std::string path = temp_path("levels.mcap");
    const Written w = write_log(path, 2000, 16 * 1024, k.compression, k.level);
    LogContents strict, indexed;
    ReadError error;
    ASSERT_TRUE(read_log(path, strict, error)) << error.what << " @" << error.offset;
    ASSERT_TRUE(read_log_indexed(path, indexed, error)) << error.what << " @" << error.offset;
    EXPECT_TRUE(strict.messages == w.messages) << k.level;
    EXPECT_TRUE(indexed.messages == w.messages) << k.level;
    EXPECT_EQ(strict.chunk_compression.count(std::string(compression_name(k.compression))), 1u);
    std::filesystem::remove(path);
  }
}

TEST(McapRoundTrip, EmptyLogIsValid) {
  const std::string path = temp_path("empty.mcap");
  Writer writer;
  std::string error;
  ASSERT_TRUE(writer.open(path, Writer::Options{}, error)) << error;
  EXPECT_TRUE(writer.flush_chunk());  // nothing open: no chunk
  ASSERT_TRUE(writer.close(error)) << error;
  LogContents strict, indexed;
  ReadError re;
  ASSERT_TRUE(read_log(path, strict, re)) << re.what;
  ASSERT_TRUE(read_log_indexed(path, indexed, re)) << re.what;
  EXPECT_TRUE(strict.messages.empty());
  EXPECT_EQ(strict.statistics.chunk_count, 0u);
  std::filesystem::remove(path);
}

TEST(McapRoundTrip, RejectsUnknownChannelAndSchema) {
  const std::string path = temp_path("unknown.mcap");
  Writer writer;
  std::string error;
  ASSERT_TRUE(writer.open(path, Writer::Options{}, error)) << error;
  EXPECT_EQ(writer.add_channel(3, "/x", "json"), 0xFFFF);  // schema 3 does not exist
  Message m;
  m.channel_id = 0;
  EXPECT_FALSE(writer.write(m));  // no channel yet
  const uint16_t schema = writer.add_schema("s", "jsonschema", "{}");
  EXPECT_EQ(schema, 1);
  EXPECT_EQ(writer.add_channel(schema, "/x", "json"), 0);
  EXPECT_TRUE(writer.write(m));
  ASSERT_TRUE(writer.close(error)) << error;
  LogContents c;
  ReadError re;
  ASSERT_TRUE(read_log(path, c, re)) << re.what;
  EXPECT_EQ(c.messages.size(), 1u);
  std::filesystem::remove(path);
}

TEST(McapRoundTrip, MissingFileIsAnError) {
  LogContents c;
  ReadError re;
  EXPECT_FALSE(read_log("/nonexistent/x.mcap", c, re));
  EXPECT_FALSE(re.what.empty());
  EXPECT_FALSE(read_log_indexed("/nonexistent/x.mcap", c, re));
}

}  // namespace
}  // namespace swiftlet::mcap
