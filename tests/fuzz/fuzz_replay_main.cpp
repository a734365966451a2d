// SPDX-License-Identifier: Apache-2.0
// The fuzz targets without libFuzzer: each argument is a file or a folder of files, and every
// file is fed once to LLVMFuzzerTestOneInput. This is how ctest `fuzz_corpus_<name>` keeps the
// committed corpus and the crashes fuzzing found passing in every build, GCC's included. A
// missing folder is skipped (a target may have no regressions yet); an empty run is a failure.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace {

void run_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<uint8_t> data(bytes.begin(), bytes.end());
  std::printf("%s (%zu bytes)\n", path.c_str(), data.size());
  std::fflush(stdout);
  LLVMFuzzerTestOneInput(data.data(), data.size());
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  size_t files = 0;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<fs::path> paths;
      for (const auto& entry : fs::directory_iterator(arg)) {
        if (entry.is_regular_file()) paths.push_back(entry.path());
      }
      std::sort(paths.begin(), paths.end());
      for (const auto& p : paths) run_file(p);
      files += paths.size();
    } else if (fs::is_regular_file(arg, ec)) {
      run_file(arg);
      ++files;
    }
  }
  if (files == 0) {
    std::fprintf(stderr, "no input files in the arguments\n");
    return 1;
  }
  std::printf("%zu inputs, no crash\n", files);
  return 0;
}
