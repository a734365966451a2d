// SPDX-License-Identifier: Apache-2.0
// The MCAP readers (core/mcap/mcap_reader.hpp) on any bytes as a whole file: strict, streaming
// (what `swiftlet replay` and the kill tests read from a cut log) and indexed. Lengths and
// offsets come from the file, so garbage must give an error with an offset inside the file,
// never a read outside it, and strict and streaming (one scan) agree on what they read.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mcap/mcap_reader.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swiftlet::mcap;
  const std::vector<uint8_t> file(data, data + size);

  LogContents strict;
  ReadError strict_error;
  const bool strict_ok = read_log(file, strict, strict_error);
  FUZZ_CHECK(strict_ok == strict_error.what.empty());
  FUZZ_CHECK(strict_ok == strict.complete);
  FUZZ_CHECK(strict_error.offset <= size);

  ReadError stopped;
  const LogContents streamed = read_log_streaming(file, stopped);
  FUZZ_CHECK(stopped.offset <= size);
  FUZZ_CHECK(streamed.messages.size() == strict.messages.size());

  LogContents indexed;
  ReadError indexed_error;
  const bool indexed_ok = read_log_indexed(file, indexed, indexed_error);
  FUZZ_CHECK(indexed_ok == indexed_error.what.empty());
  FUZZ_CHECK(indexed_error.offset <= size);
  return 0;
}
