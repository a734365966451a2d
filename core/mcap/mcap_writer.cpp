// SPDX-License-Identifier: Apache-2.0
// MCAP writer (see mcap_writer.hpp). Layout written:
//   magic Header [Schema|Channel]* (Chunk MessageIndex*)* DataEnd
//   Schema* Channel* Statistics ChunkIndex* SummaryOffset* Footer magic
#include "core/mcap/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>

#include "core/mcap/mcap_records.hpp"

namespace swiftlet::mcap {
namespace {

uint32_t crc_update(uint32_t crc, const char* data, size_t size) {
  // zlib's crc32 takes uInt lengths; feed large buffers in pieces.
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = static_cast<uint32_t>(crc32(crc, reinterpret_cast<const Bytef*>(data), n));
    data += n;
    size -= n;
  }
  return crc;
}

void put_schema(ByteWriter& w, const Schema& s) {
  const size_t at = w.begin_record(Opcode::kSchema);
  w.u16(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.str(s.data);
  w.end_record(at);
}

void put_channel(ByteWriter& w, const ChannelInfo& c) {
  const size_t at = w.begin_record(Opcode::kChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str(c.message_encoding);
  const size_t map_at = w.size();
  w.u32(0);
  for (const auto& [k, v] : c.metadata) {
    w.str(k);
    w.str(v);
  }
  w.patch_u32(map_at, static_cast<uint32_t>(w.size() - map_at - 4));
  w.end_record(at);
}

}  // namespace

Writer::~Writer() {
  if (fd_ >= 0) {
    std::string ignored;
    close(ignored);
  }
}

void Writer::fail(const std::string& what) {
  if (io_error_.empty()) io_error_ = what;
}

bool Writer::emit(const std::string& bytes) {
  if (fd_ < 0 || !io_error_.empty()) return false;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("write failed: ") + std::strerror(errno));
      return false;
    }
    done += static_cast<size_t>(n);
  }
  data_crc_ = crc_update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
  return true;
}

bool Writer::open(const std::string& path, const Options& options, std::string& error) {
  if (fd_ >= 0) {
    error = "mcap writer already open";
    return false;
  }
  options_ = options;
  io_error_.clear();
  offset_ = 0;
  data_crc_ = 0;
  schemas_.clear();
  channels_.clear();
  channel_counts_.clear();
  message_count_ = 0;
  start_time_ns_ = end_time_ns_ = 0;
  chunk_indexes_.clear();
  chunk_records_.clear();
  chunk_index_.clear();
  chunk_messages_ = 0;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error = "cannot open " + path + " for writing: " + std::strerror(errno);
    return false;
  }
  out_.assign(kMagic, kMagicSize);
  ByteWriter w(out_);
  const size_t at = w.begin_record(Opcode::kHeader);
  w.str(options_.profile);
  w.str(options_.library);
  w.end_record(at);
  if (!emit(out_)) {
    error = io_error_;
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  chunk_records_.reserve(options_.chunk_size_bytes + 1024);
  return true;
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (fd_ < 0 || schemas_.size() >= 0xFFFF) return 0;
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  out_.clear();
  ByteWriter w(out_);
  put_schema(w, s);
  if (!emit(out_)) return 0;
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  // Channel ids start at 0 and 0xFFFF is kept free so a caller can use it as "invalid".
  if (fd_ < 0 || channels_.size() >= 0xFFFF || schema_id > schemas_.size()) return 0xFFFF;
  ChannelInfo c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  out_.clear();
  ByteWriter w(out_);
  put_channel(w, c);
  if (!emit(out_)) return 0xFFFF;
  channels_.push_back(std::move(c));
  channel_counts_.push_back(0);
  chunk_index_.emplace_back();
  return channels_.back().id;
}

bool Writer::write(const Message& m) {
  if (fd_ < 0 || !io_error_.empty() || m.channel_id >= channels_.size()) return false;
  const uint64_t offset_in_chunk = chunk_records_.size();
  ByteWriter w(chunk_records_);
  w.u8(static_cast<uint8_t>(Opcode::kMessage));
  w.u64(kMessageFixedSize + m.data.size());
  w.u16(m.channel_id);
  w.u32(m.sequence);
  w.u64(m.log_time_ns);
  w.u64(m.publish_time_ns);
  w.bytes(m.data);
  chunk_index_[m.channel_id].emplace_back(m.log_time_ns, offset_in_chunk);
  if (chunk_messages_ == 0 || m.log_time_ns < chunk_start_ns_) chunk_start_ns_ = m.log_time_ns;
  if (chunk_messages_ == 0 || m.log_time_ns > chunk_end_ns_) chunk_end_ns_ = m.log_time_ns;
  if (message_count_ == 0 || m.log_time_ns < start_time_ns_) start_time_ns_ = m.log_time_ns;
  if (message_count_ == 0 || m.log_time_ns > end_time_ns_) end_time_ns_ = m.log_time_ns;
  ++chunk_messages_;
  ++message_count_;
  ++channel_counts_[m.channel_id];
  if (chunk_records_.size() >= options_.chunk_size_bytes) return flush_chunk();
  return true;
}

bool Writer::flush_chunk() {
  if (fd_ < 0 || !io_error_.empty()) return false;
  if (chunk_messages_ == 0) return true;
  ChunkIndexEntry entry{};
  entry.start_time_ns = chunk_start_ns_;
  entry.end_time_ns = chunk_end_ns_;
  entry.chunk_offset = offset_;
  entry.records_size = chunk_records_.size();

  out_.clear();
  ByteWriter w(out_);
  const size_t at = w.begin_record(Opcode::kChunk);
  w.u64(chunk_start_ns_);
  w.u64(chunk_end_ns_);
  w.u64(chunk_records_.size());  // uncompressed_size
  w.u32(crc_update(0, chunk_records_.data(), chunk_records_.size()));  // of the uncompressed records
  w.str(compression_name(options_.compression));
  const size_t records_length_at = w.size();
  w.u64(0);
  std::string error;
  if (!compressor_.compress(options_.compression, options_.compression_level, chunk_records_, out_, error)) {
    fail("chunk compression failed: " + error);
    return false;
  }
  entry.compressed_size = out_.size() - records_length_at - 8;
  w.patch_u64(records_length_at, entry.compressed_size);
  w.end_record(at);
  entry.chunk_length = out_.size();

  // One MessageIndex per channel with messages in this chunk, right after the chunk.
  for (size_t ch = 0; ch < chunk_index_.size(); ++ch) {
    auto& list = chunk_index_[ch];
    if (list.empty()) continue;
    entry.message_index_offsets[static_cast<uint16_t>(ch)] = entry.chunk_offset + out_.size();
    const size_t mi = w.begin_record(Opcode::kMessageIndex);
    w.u16(static_cast<uint16_t>(ch));
    w.u32(static_cast<uint32_t>(list.size() * 16));
    for (const auto& [t, off] : list) {
      w.u64(t);
      w.u64(off);
    }
    w.end_record(mi);
    list.clear();
  }
  entry.message_index_length = out_.size() - entry.chunk_length;
  chunk_records_.clear();
  chunk_messages_ = 0;
  if (!emit(out_)) return false;
  chunk_indexes_.push_back(std::move(entry));
  return true;
}

bool Writer::close(std::string& error) {
  if (fd_ < 0) {
    error = "mcap writer not open";
    return false;
  }
  flush_chunk();
  out_.clear();
  {
    ByteWriter w(out_);
    const size_t at = w.begin_record(Opcode::kDataEnd);
    w.u32(data_crc_);  // CRC of everything before this record, from the leading magic on
    w.end_record(at);
  }
  emit(out_);

  // Summary: records grouped by opcode, each group located by a SummaryOffset record.
  const uint64_t summary_start = offset_;
  out_.clear();
  ByteWriter w(out_);
  struct Group {
    Opcode op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& body) {
    const size_t before = out_.size();
    body();
    if (out_.size() > before) groups.push_back({op, summary_start + before, out_.size() - before});
  };
  group(Opcode::kSchema, [&] {
    for (const auto& s : schemas_) put_schema(w, s);
  });
  group(Opcode::kChannel, [&] {
    for (const auto& c : channels_) put_channel(w, c);
  });
  group(Opcode::kStatistics, [&] {
    const size_t at = w.begin_record(Opcode::kStatistics);
    w.u64(message_count_);
    w.u16(static_cast<uint16_t>(schemas_.size()));
    w.u32(static_cast<uint32_t>(channels_.size()));
    w.u32(0);  // attachments
    w.u32(0);  // metadata
    w.u32(static_cast<uint32_t>(chunk_indexes_.size()));
    w.u64(start_time_ns_);
    w.u64(end_time_ns_);
    w.u32(static_cast<uint32_t>(channels_.size() * 10));
    for (size_t ch = 0; ch < channels_.size(); ++ch) {
      w.u16(static_cast<uint16_t>(ch));
      w.u64(channel_counts_[ch]);
    }
    w.end_record(at);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const auto& e : chunk_indexes_) {
      const size_t at = w.begin_record(Opcode::kChunkIndex);
      w.u64(e.start_time_ns);
      w.u64(e.end_time_ns);
      w.u64(e.chunk_offset);
      w.u64(e.chunk_length);
      w.u32(static_cast<uint32_t>(e.message_index_offsets.size() * 10));
      for (const auto& [ch, off] : e.message_index_offsets) {
        w.u16(ch);
        w.u64(off);
      }
      w.u64(e.message_index_length);
      w.str(compression_name(options_.compression));
      w.u64(e.compressed_size);
      w.u64(e.records_size);  // uncompressed_size
      w.end_record(at);
    }
  });
  const uint64_t summary_offset_start = summary_start + out_.size();
  for (const auto& g : groups) {
    const size_t at = w.begin_record(Opcode::kSummaryOffset);
    w.u8(static_cast<uint8_t>(g.op));
    w.u64(g.start);
    w.u64(g.length);
    w.end_record(at);
  }
  // Footer written with its final length: the CRC below covers the opcode and length too.
  w.u8(static_cast<uint8_t>(Opcode::kFooter));
  w.u64(kFooterContentSize);
  w.u64(summary_start);
  w.u64(summary_offset_start);
  // summary_crc covers the summary, the summary offsets and the footer up to this field.
  w.u32(crc_update(0, out_.data(), out_.size()));
  w.bytes(std::string_view(kMagic, kMagicSize));
  emit(out_);

  if (::close(fd_) != 0) fail(std::string("close failed: ") + std::strerror(errno));
  fd_ = -1;
  if (!io_error_.empty()) {
    error = io_error_;
    return false;
  }
  return true;
}

}  // namespace swiftlet::mcap
