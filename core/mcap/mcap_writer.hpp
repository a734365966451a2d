// SPDX-License-Identifier: Apache-2.0
// MCAP writer for the recorder: chunks compressed with zstd (default), lz4 or not at all (CRC of
// the uncompressed records, time range, message indexes after each chunk), Schema/Channel records in the data section as soon as they are added (so a streaming
// reader of a killed recording can decode every complete chunk), and on close() DataEnd, a summary
// (Schema, Channel, Statistics, ChunkIndex groups), SummaryOffsets and the Footer. Each finished
// chunk goes to the kernel with write(2) at once: a killed process loses at most the open chunk.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mcap/mcap_compression.hpp"
#include "core/mcap/mcap_types.hpp"

namespace swiftlet::mcap {

class Writer {
 public:
  struct Options {
    std::string profile;
    std::string library = "swiftlet";
    size_t chunk_size_bytes = 256 * 1024;  // close a chunk once its records reach this size
    Compression compression = Compression::Zstd;
    int compression_level = 0;  // 0: the codec's fast default (see mcap_compression.hpp)
  };

  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // finishes the file (close()) if still open

  bool open(const std::string& path, const Options& options, std::string& error);  // truncates
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);  // ids from 1; 0 on error
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});  // ids from 0; 0xFFFF on error
  bool write(const Message& m);  // false if not open, unknown channel or an I/O error
  bool flush_chunk();            // write the open chunk (and its message indexes) now
  bool close(std::string& error);
  bool is_open() const { return fd_ >= 0; }

  uint64_t message_count() const { return message_count_; }
  uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndexEntry {
    uint64_t start_time_ns, end_time_ns, chunk_offset, chunk_length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length, records_size, compressed_size;
  };
  bool emit(const std::string& bytes);  // write(2) all of it, advance offset_, extend data CRC
  void fail(const std::string& what);

  int fd_ = -1;
  Options options_;
  std::string io_error_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;  // running CRC32 of every byte from the leading magic up to DataEnd
  std::vector<Schema> schemas_;
  std::vector<ChannelInfo> channels_;
  std::vector<uint64_t> channel_counts_;
  uint64_t message_count_ = 0;
  uint64_t start_time_ns_ = 0, end_time_ns_ = 0;
  std::vector<ChunkIndexEntry> chunk_indexes_;

  // The open chunk: its records and, per channel, (log_time, offset in records) for the index.
  std::string chunk_records_;
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  size_t chunk_messages_ = 0;
  std::string out_;  // reused serialization buffer
  Compressor compressor_;
};

}  // namespace swiftlet::mcap
