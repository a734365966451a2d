// SPDX-License-Identifier: Apache-2.0
// Runs the real `swiftlet` binary (as users and CI do) and reads what it wrote.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swiftlet::testing {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

// Runs the binary with `args`; stdout and stderr together, or stdout only (logging goes to stderr).
inline RunResult run_swiftlet(const std::string& args, bool with_stderr = true) {
  const auto log = std::filesystem::temp_directory_path() / ("swiftlet_run_" + std::to_string(::getpid()) + ".log");
  const std::string cmd =
      std::string(SWIFTLET_BINARY) + " " + args + " > " + log.string() + (with_stderr ? " 2>&1" : " 2>/dev/null");
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  std::filesystem::remove(log);
  return r;
}
inline RunResult run_stdout(const std::string& args) { return run_swiftlet(args, false); }

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The folders fresh_dir() made in this process, removed when it exits (set SWIFTLET_KEEP_TEST_DIRS
// to keep them for a look).
inline std::vector<std::filesystem::path>& made_dirs() {
  static std::vector<std::filesystem::path> dirs;
  return dirs;
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("swiftlet_it_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (made_dirs().empty() && std::getenv("SWIFTLET_KEEP_TEST_DIRS") == nullptr) {
    std::atexit([] {
      std::error_code ec;
      for (const auto& d : made_dirs()) std::filesystem::remove_all(d, ec);
    });
  }
  made_dirs().push_back(dir);
  return dir;
}

}  // namespace swiftlet::testing
