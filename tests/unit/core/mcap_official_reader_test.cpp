// SPDX-License-Identifier: Apache-2.0
// Our MCAP files read by the official TypeScript library (@mcap/core via
// tools/mcap-check/check.mjs): the indexed reader must see every message, channel and per-channel
// count we wrote; its streaming reader on a copy cut mid-file must get exactly the complete chunks.
// For uncompressed, zstd (our default) and lz4 chunks, which it decompresses with the reference
// libraries (WebAssembly builds, as Foxglove does).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

const std::string kCheck = std::string(SWIFTLET_SOURCE_DIR) + "/tools/mcap-check/check.mjs";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string b(static_cast<size_t>(std::max<std::streamoff>(0, in.tellg())), ' ');
  in.seekg(0);
  in.read(b.data(), static_cast<std::streamsize>(b.size()));
  return b;
}

bool run(const std::string& command, std::string& output) {
  FILE* p = popen(command.c_str(), "r");
  if (!p) return false;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  return pclose(p) == 0;
}

void require_node() {
  std::string out;
  ASSERT_TRUE(run("node --version 2>/dev/null", out)) << "node is missing: run make deps";
  for (const char* package : {"@mcap/core", "@foxglove/wasm-zstd", "@foxglove/wasm-lz4"}) {
    ASSERT_TRUE(std::filesystem::exists(std::string(SWIFTLET_SOURCE_DIR) + "/tools/mcap-check/node_modules/" + package))
        << "tools/mcap-check/node_modules/" << package << " is missing: run make deps";
  }
}

nlohmann::json check(const std::string& path, bool streaming) {
  std::string out;
  const bool ok = run("node " + kCheck + " " + path + (streaming ? " --streaming" : "") + " 2>&1", out);
  EXPECT_TRUE(ok) << out;
  auto j = nlohmann::json::parse(out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << out;
  return j;
}

std::string label(Compression c) { return c == Compression::None ? "none" : std::string(compression_name(c)); }

std::string param_label(const ::testing::TestParamInfo<Compression>& p) { return label(p.param); }

class McapOfficialReader : public ::testing::TestWithParam<Compression> {};

TEST_P(McapOfficialReader, IndexedAndStreamingReadOurLog) {
  require_node();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("swiftlet_" + std::to_string(::getpid()) + "_official_" + label(GetParam()) + ".mcap"))
                               .string();
  const std::string cut_path = path + ".cut";
  Writer w;
  std::string error;
  Writer::Options options;
  options.chunk_size_bytes = 8 * 1024;
  options.compression = GetParam();
  ASSERT_TRUE(w.open(path, options, error)) << error;
  const uint16_t imu = w.add_schema("swiftlet.ImuSample", "jsonschema", R"({"type":"object"})");
  const uint16_t est = w.add_schema("swiftlet.StateEstimate", "jsonschema", R"({"type":"object"})");
  const std::string topics[] = {"/imu", "/estimate", "/pose"};
  const uint16_t ch[] = {w.add_channel(imu, topics[0], "json", {{"rate_hz", "1000"}}), w.add_channel(est, topics[1], "json"),
                         w.add_channel(est, topics[2], "json")};
  std::map<std::string, size_t> per_channel;
  std::vector<size_t> messages_after_chunk;
  size_t n = 0;
  for (size_t i = 0; i < 3000; ++i) {
    const size_t k = i % 7 == 0 ? 2 : (i % 3 == 0 ? 1 : 0);
    Message m{ch[k], static_cast<uint32_t>(i), 1'000'000 * i, 1'000'000 * i, R"({"i":)" + std::to_string(i) + "}"};
    const uint64_t before = w.bytes_written();
    ASSERT_TRUE(w.write(m));
    ++per_channel[topics[k]];
    ++n;
    if (w.bytes_written() != before) messages_after_chunk.push_back(n);
  }
  ASSERT_TRUE(w.close(error)) << error;
  ASSERT_GT(messages_after_chunk.size(), 4u);

  const nlohmann::json indexed = check(path, false);
  EXPECT_EQ(indexed.value("messages", -1), 3000);
  EXPECT_EQ(indexed["channels"], nlohmann::json(std::vector<std::string>(std::begin(topics), std::end(topics))));
  EXPECT_EQ(indexed["schemas"], nlohmann::json({"swiftlet.ImuSample", "swiftlet.StateEstimate"}));
  for (const auto& [topic, count] : per_channel) EXPECT_EQ(indexed["per_channel"].value(topic, 0), count) << topic;
  EXPECT_EQ(indexed.value("statistics_message_count", -1), 3000);
  const nlohmann::json compression = nlohmann::json::array({std::string(compression_name(GetParam()))});
  EXPECT_EQ(indexed["compression"], compression) << indexed.dump();
  const nlohmann::json streamed = check(path, true);
  EXPECT_EQ(streamed.value("messages", -1), 3000);
  EXPECT_TRUE(streamed.value("complete", false));
  EXPECT_EQ(streamed["compression"], compression) << streamed.dump();

  // Cut in the middle: find chunk ends by walking the top-level records.
  const std::string bytes = slurp(path);
  const size_t cut = bytes.size() / 2;
  size_t complete = 0, chunk_no = 0;
  for (size_t pos = 8; pos + 9 <= bytes.size();) {
    uint64_t len = 0;
    for (int i = 7; i >= 0; --i) len = (len << 8) | static_cast<uint8_t>(bytes[pos + 1 + static_cast<size_t>(i)]);
    if (bytes[pos] == 0x06) {
      if (pos + 9 + len <= cut) complete = messages_after_chunk[chunk_no];
      ++chunk_no;
    }
    if (bytes[pos] == 0x0F) break;
    pos += 9 + len;
  }
  ASSERT_GT(complete, 0u);
  ASSERT_LT(complete, 3000u);
  std::ofstream(cut_path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
  const nlohmann::json partial = check(cut_path, true);
  EXPECT_EQ(partial.value("messages", -1), static_cast<int>(complete)) << partial.dump();
  EXPECT_FALSE(partial.value("complete", true));
  EXPECT_FALSE(partial.contains("error")) << partial.dump();
  std::filesystem::remove(path);
  std::filesystem::remove(cut_path);
}

INSTANTIATE_TEST_SUITE_P(Codecs, McapOfficialReader,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         param_label);

}  // namespace
}  // namespace swiftlet::mcap
