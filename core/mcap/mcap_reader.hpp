// SPDX-License-Identifier: Apache-2.0
// MCAP readers for logs written by mcap::Writer (chunks uncompressed, zstd or lz4, as the spec
// names them; any other compression is an error at the chunk's offset): strict (whole file must be
// valid: magic, lengths, CRCs, summary and footer consistent with the data), streaming (records in
// order up to the first incomplete or corrupt one: what survives a killed recorder) and indexed
// (footer -> summary -> chunk indexes -> chunks). Lengths come from the file and are never
// trusted: every read is bounds-checked, so garbage gives an error with its byte offset.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mcap/mcap_types.hpp"

namespace swiftlet::mcap {

struct ReadError {
  uint64_t offset = 0;  // byte offset of the problem in the file
  std::string what;     // empty if nothing went wrong
};

struct Statistics {
  bool present = false;
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct LogContents {
  std::vector<Schema> schemas;      // by id
  std::vector<ChannelInfo> channels;  // by id
  std::vector<Message> messages;    // file order
  Statistics statistics;            // from the summary (if it was reached)
  std::map<std::string, uint32_t> chunk_compression;  // chunks read, by compression ("" = none)
  bool complete = false;            // footer read and valid
};

bool read_log(const std::string& path, LogContents& out, ReadError& error);
LogContents read_log_streaming(const std::string& path, ReadError& stopped_at);
bool read_log_indexed(const std::string& path, LogContents& out, ReadError& error);
// The same on a whole file's bytes in memory (what the fuzzer feeds; offsets are into `file`).
bool read_log(const std::vector<uint8_t>& file, LogContents& out, ReadError& error);
LogContents read_log_streaming(const std::vector<uint8_t>& file, ReadError& stopped_at);
bool read_log_indexed(const std::vector<uint8_t>& file, LogContents& out, ReadError& error);

}  // namespace swiftlet::mcap
