// SPDX-License-Identifier: Apache-2.0
// A recorder killed with SIGKILL: a forked child writes messages with flush_chunk() every N
// messages, leaves a partial chunk open and blocks; the parent waits for 3 chunks on disk, kills
// it, and the streaming reader must recover exactly the flushed chunks' messages.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "core/mcap/mcap_reader.hpp"
#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::mcap {
namespace {

constexpr size_t kPerChunk = 50;
constexpr size_t kChunks = 3;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string b(static_cast<size_t>(std::max<std::streamoff>(0, in.tellg())), ' ');
  in.seekg(0);
  in.read(b.data(), static_cast<std::streamsize>(b.size()));
  return b;
}

size_t chunks_on_disk(const std::string& path) {
  const std::string b = slurp(path);
  size_t chunks = 0;
  for (size_t pos = 8; pos + 9 <= b.size();) {
    uint64_t len = 0;
    for (int i = 7; i >= 0; --i) len = (len << 8) | static_cast<uint8_t>(b[pos + 1 + static_cast<size_t>(i)]);
    if (len > b.size() - pos - 9) break;
    if (b[pos] == 0x06) ++chunks;
    pos += 9 + len;
  }
  return chunks;
}

[[noreturn]] void child(const std::string& path) {
  Writer w;
  std::string error;
  Writer::Options options;
  options.chunk_size_bytes = 1 << 20;  // never full: only flush_chunk() closes chunks
  if (!w.open(path, options, error)) _exit(3);
  const uint16_t s = w.add_schema("swiftlet.ImuSample", "jsonschema", "{}");
  const uint16_t ch = w.add_channel(s, "/imu", "json");
  for (size_t i = 0; i < kPerChunk * kChunks + 20; ++i) {
    Message m{ch, static_cast<uint32_t>(i), 1000 * i, 1000 * i, R"({"i":)" + std::to_string(i) + "}"};
    if (!w.write(m)) _exit(4);
    if ((i + 1) % kPerChunk == 0 && !w.flush_chunk()) _exit(5);
  }
  for (;;) pause();  // 20 messages stay in the open chunk, lost by the kill
}

TEST(McapSigkill, StreamingReaderRecoversFlushedChunks) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("swiftlet_" + std::to_string(::getpid()) + "_killed.mcap")).string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) child(path);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  while (chunks_on_disk(path) < kChunks && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited early with " << WEXITSTATUS(status);
  ASSERT_EQ(chunks_on_disk(path), kChunks);

  ReadError stopped;
  const LogContents got = read_log_streaming(path, stopped);
  EXPECT_FALSE(got.complete);
  ASSERT_EQ(got.messages.size(), kPerChunk * kChunks) << stopped.what;
  for (size_t i = 0; i < got.messages.size(); ++i) EXPECT_EQ(got.messages[i].sequence, i);
  ASSERT_EQ(got.channels.size(), 1u);
  EXPECT_EQ(got.channels[0].topic, "/imu");

  LogContents strict;
  ReadError error;
  EXPECT_FALSE(read_log(path, strict, error));
  EXPECT_NE(error.what.find("truncated"), std::string::npos) << error.what;
  EXPECT_EQ(error.offset, std::filesystem::file_size(path));  // the next record would start there
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace swiftlet::mcap
