// SPDX-License-Identifier: Apache-2.0
// Logging: the async default logger writes to the file it was given at the requested level, and
// shutdown_logging() flushes everything queued; logging can be set up again afterwards.
#include "core/logging.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <spdlog/spdlog.h>

namespace swiftlet {
namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(LoggingTest, FileSinkGetsMessagesAtOrAboveLevelAfterShutdown) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("swiftlet_log_test_" + std::to_string(::getpid()) + ".log")).string();
  init_logging("info", path);
  for (int i = 0; i < 20; ++i) spdlog::info("line {}", i);
  spdlog::debug("hidden debug message");
  spdlog::warn("a warning");
  shutdown_logging();
  const std::string text = read_all(path);
  EXPECT_NE(text.find("line 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("line 19\n"), std::string::npos);
  EXPECT_NE(text.find("[warning] a warning"), std::string::npos);
  EXPECT_EQ(text.find("hidden debug message"), std::string::npos);
  std::remove(path.c_str());

  // Set up again (other tests and the runtime log warnings through the default logger).
  init_logging("warn");
  ASSERT_NE(spdlog::default_logger(), nullptr);
  EXPECT_EQ(spdlog::default_logger()->level(), spdlog::level::warn);
  EXPECT_EQ(spdlog::default_logger()->name(), "swiftlet");
}

}  // namespace
}  // namespace swiftlet
