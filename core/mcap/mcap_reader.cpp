// SPDX-License-Identifier: Apache-2.0
// MCAP readers (see mcap_reader.hpp). The strict and streaming readers share one in-order scan:
// a chunk's schemas, channels and messages are committed only once the whole chunk record is
// present, decompresses and its CRC matches, so the streaming result of a cut file is exactly the
// complete chunks before the cut; strict additionally requires the scan to reach a consistent
// footer. The summary section is parsed in one place (parse_summary) for the scan and the indexed
// reader, which then check it against the data section in their own way.
#include "core/mcap/mcap_reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <string_view>
#include <utility>

#include "core/mcap/mcap_compression.hpp"
#include "core/mcap/mcap_records.hpp"

namespace swiftlet::mcap {
namespace {

using Bytes = std::vector<uint8_t>;

uint32_t crc_of(const uint8_t* data, size_t size) {
  uint32_t crc = 0;
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = static_cast<uint32_t>(crc32(crc, data, n));
    data += n;
    size -= n;
  }
  return crc;
}

std::string at_byte(uint64_t offset) { return " at byte " + std::to_string(offset); }

bool fail(ReadError& e, uint64_t offset, std::string what) {
  e.offset = offset;
  e.what = std::move(what);
  return false;
}

const char* op_name(uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "MessageIndex";
    case Opcode::kChunkIndex: return "ChunkIndex";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "AttachmentIndex";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "MetadataIndex";
    case Opcode::kSummaryOffset: return "SummaryOffset";
    case Opcode::kDataEnd: return "DataEnd";
  }
  return "unknown";
}

bool load_file(const std::string& path, Bytes& data, ReadError& e) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return fail(e, 0, "cannot open " + path);
  const std::streamoff size = in.tellg();
  if (size < 0) return fail(e, 0, "cannot size " + path);
  data.resize(static_cast<size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(data.data()), size)) return fail(e, 0, "cannot read " + path);
  return true;
}

// One record located in the file: opcode at `offset`, content [offset + 9, offset + 9 + length).
struct Record {
  uint8_t op = 0;
  uint64_t offset = 0;
  const uint8_t* content = nullptr;
  size_t length = 0;
  uint64_t end() const { return offset + kRecordPrefixSize + length; }
  uint64_t content_offset() const { return offset + kRecordPrefixSize; }
  ByteCursor cursor() const { return ByteCursor(content, length); }
};

// Reads the record at `pos` of base[0, end); `file_base` is the file offset of base[0].
bool read_record(const uint8_t* base, size_t pos, size_t end, uint64_t file_base, Record& r, ReadError& e) {
  const size_t left = end - pos;
  if (left < kRecordPrefixSize) {
    return fail(e, file_base + pos,
                "truncated record" + at_byte(file_base + pos) + ": need " + std::to_string(kRecordPrefixSize) +
                    " bytes, " + std::to_string(left) + " left");
  }
  ByteCursor c(base + pos, left);
  uint64_t length = 0;
  c.u8(r.op);
  c.u64(length);
  if (length > left - kRecordPrefixSize) {
    // Report in unsigned arithmetic that cannot wrap even for a garbage length.
    const std::string need = length > (UINT64_MAX - kRecordPrefixSize) ? std::string("more than 2^64")
                                                                       : std::to_string(length + kRecordPrefixSize);
    return fail(e, file_base + pos,
                std::string("truncated ") + op_name(r.op) + " record" + at_byte(file_base + pos) + ": need " + need +
                    " bytes, " + std::to_string(left) + " left");
  }
  r.offset = file_base + pos;
  r.content = base + pos + kRecordPrefixSize;
  r.length = static_cast<size_t>(length);
  return true;
}

bool bad_field(ReadError& e, const Record& r, const char* field) {
  return fail(e, r.offset, std::string("malformed ") + op_name(r.op) + " record" + at_byte(r.offset) + ": " + field +
                               " runs past the record end");
}

bool parse_string_map(ByteCursor& c, std::map<std::string, std::string>& m) {
  uint32_t n = 0;
  if (!c.u32(n) || n > c.remaining()) return false;
  ByteCursor inner(c.here(), n);
  c.skip(n);
  while (inner.remaining() > 0) {
    std::string k, v;
    if (!inner.str(k) || !inner.str(v)) return false;
    m[std::move(k)] = std::move(v);
  }
  return true;
}

bool parse_u16_u64_map(ByteCursor& c, std::map<uint16_t, uint64_t>& m) {
  uint32_t n = 0;
  if (!c.u32(n) || n > c.remaining() || n % 10 != 0) return false;
  for (uint32_t i = 0; i < n / 10; ++i) {
    uint16_t k = 0;
    uint64_t v = 0;
    c.u16(k);
    c.u64(v);
    m[k] = v;
  }
  return true;
}

bool parse_schema(const Record& r, Schema& s, ReadError& e) {
  ByteCursor c = r.cursor();
  if (!c.u16(s.id) || !c.str(s.name) || !c.str(s.encoding) || !c.str(s.data)) return bad_field(e, r, "a field");
  if (s.id == 0) return fail(e, r.offset, "Schema record with id 0" + at_byte(r.offset));
  return true;
}

bool parse_channel(const Record& r, ChannelInfo& ch, ReadError& e) {
  ByteCursor c = r.cursor();
  if (!c.u16(ch.id) || !c.u16(ch.schema_id) || !c.str(ch.topic) || !c.str(ch.message_encoding) ||
      !parse_string_map(c, ch.metadata)) {
    return bad_field(e, r, "a field");
  }
  return true;
}

bool parse_message(const Record& r, Message& m, ReadError& e) {
  ByteCursor c = r.cursor();
  if (!c.u16(m.channel_id) || !c.u32(m.sequence) || !c.u64(m.log_time_ns) || !c.u64(m.publish_time_ns)) {
    return bad_field(e, r, "the fixed fields");
  }
  m.data.assign(reinterpret_cast<const char*>(c.here()), c.remaining());
  return true;
}

struct MessageIndexRecord {
  uint16_t channel_id = 0;
  std::vector<std::pair<uint64_t, uint64_t>> entries;  // (log_time, offset in chunk records)
};

bool parse_message_index(const Record& r, MessageIndexRecord& mi, ReadError& e) {
  ByteCursor c = r.cursor();
  uint32_t n = 0;
  if (!c.u16(mi.channel_id) || !c.u32(n) || n > c.remaining() || n % 16 != 0) return bad_field(e, r, "the entries");
  mi.entries.resize(n / 16);  // bounded by the record, which is bounded by the file
  for (auto& [t, off] : mi.entries) {
    c.u64(t);
    c.u64(off);
  }
  return true;
}

struct ChunkIndexRecord {
  uint64_t offset = 0;  // of the ChunkIndex record itself, for errors
  uint64_t start_time = 0, end_time = 0, chunk_offset = 0, chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

bool parse_chunk_index(const Record& r, ChunkIndexRecord& ci, ReadError& e) {
  ByteCursor c = r.cursor();
  ci.offset = r.offset;
  if (!c.u64(ci.start_time) || !c.u64(ci.end_time) || !c.u64(ci.chunk_offset) || !c.u64(ci.chunk_length) ||
      !parse_u16_u64_map(c, ci.message_index_offsets) || !c.u64(ci.message_index_length) || !c.str(ci.compression) ||
      !c.u64(ci.compressed_size) || !c.u64(ci.uncompressed_size)) {
    return bad_field(e, r, "a field");
  }
  return true;
}

bool parse_statistics(const Record& r, Statistics& s, ReadError& e) {
  ByteCursor c = r.cursor();
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachments = 0, metadata = 0;
  uint64_t t0 = 0, t1 = 0;
  if (!c.u64(s.message_count) || !c.u16(schema_count) || !c.u32(channel_count) || !c.u32(attachments) ||
      !c.u32(metadata) || !c.u32(s.chunk_count) || !c.u64(t0) || !c.u64(t1) ||
      !parse_u16_u64_map(c, s.channel_message_counts)) {
    return bad_field(e, r, "a field");
  }
  s.present = true;
  return true;
}

struct Footer {
  uint64_t summary_start = 0, summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

bool parse_footer(const Record& r, Footer& f, ReadError& e) {
  ByteCursor c = r.cursor();
  if (r.length != kFooterContentSize) {
    return fail(e, r.offset, "Footer record" + at_byte(r.offset) + " has length " + std::to_string(r.length) +
                                 ", expected " + std::to_string(kFooterContentSize));
  }
  c.u64(f.summary_start);
  c.u64(f.summary_offset_start);
  c.u32(f.summary_crc);
  return true;
}

// Known schemas and channels; a record sharing an id with an earlier one must be identical.
struct Dictionary {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, ChannelInfo> channels;

  bool add_schema(const Schema& s, uint64_t offset, ReadError& e) {
    auto [it, inserted] = schemas.emplace(s.id, s);
    if (!inserted && !(it->second == s)) {
      return fail(e, offset, "Schema " + std::to_string(s.id) + at_byte(offset) + " differs from an earlier one");
    }
    return true;
  }
  bool add_channel(const ChannelInfo& ch, uint64_t offset, ReadError& e) {
    if (ch.schema_id != 0 && schemas.count(ch.schema_id) == 0) {
      return fail(e, offset, "Channel " + std::to_string(ch.id) + at_byte(offset) + " refers to unknown schema " +
                                 std::to_string(ch.schema_id));
    }
    auto [it, inserted] = channels.emplace(ch.id, ch);
    if (!inserted && !(it->second == ch)) {
      return fail(e, offset, "Channel " + std::to_string(ch.id) + at_byte(offset) + " differs from an earlier one");
    }
    return true;
  }
};

// Where a chunk is and what its header says; what ChunkIndex records are checked against.
struct ChunkInfo {
  uint64_t offset = 0, length = 0, start_time = 0, end_time = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

// What a decoded chunk held: messages (file order) and, by offset in its (uncompressed) records,
// each message's (channel, log_time) so message indexes can be checked against it.
struct DecodedChunk {
  ChunkInfo info;
  std::vector<Message> messages;
  std::map<uint64_t, std::pair<uint16_t, uint64_t>> message_at;
  std::set<uint16_t> channels_used;
};

// Decodes a Chunk record (decompressing its records if needed); `dict` gains the chunk's
// Schema/Channel records only on success. Every error is reported at the chunk's offset or, for
// an uncompressed chunk, at the offending record inside it.
bool decode_chunk(const Record& r, Dictionary& dict, DecodedChunk& out, ReadError& e) {
  ByteCursor c = r.cursor();
  ChunkInfo& info = out.info;
  uint64_t records_length = 0;
  uint32_t crc = 0;
  if (!c.u64(info.start_time) || !c.u64(info.end_time) || !c.u64(info.uncompressed_size) || !c.u32(crc) ||
      !c.str(info.compression) || !c.u64(records_length)) {
    return bad_field(e, r, "the chunk header");
  }
  if (records_length > c.remaining()) {
    return fail(e, r.offset, "Chunk" + at_byte(r.offset) + ": records length " + std::to_string(records_length) +
                                 " exceeds the " + std::to_string(c.remaining()) + " bytes left in the record");
  }
  Compression kind = Compression::None;
  if (!compression_from_name(info.compression, kind)) {
    return fail(e, r.offset, "Chunk" + at_byte(r.offset) + " uses unknown compression '" + info.compression +
                                 "' (this reader knows none, zstd and lz4)");
  }
  const uint8_t* records = c.here();
  size_t size = static_cast<size_t>(records_length);
  // Inner records are located by file offset when stored as they are, by offset in the
  // decompressed records otherwise (then errors are reported at the chunk).
  uint64_t records_file_offset = r.content_offset() + c.pos();
  Bytes decompressed;
  if (kind == Compression::None) {
    if (info.uncompressed_size != records_length) {
      return fail(e, r.offset, "Chunk" + at_byte(r.offset) + ": uncompressed_size " +
                                   std::to_string(info.uncompressed_size) + " != records length " +
                                   std::to_string(records_length));
    }
  } else {
    std::string why;
    if (!decompress(kind, records, size, info.uncompressed_size, decompressed, why)) {
      return fail(e, r.offset, "Chunk" + at_byte(r.offset) + ": its " + info.compression + " records (" +
                                   std::to_string(records_length) + " bytes) do not decompress: " + why);
    }
    records = decompressed.data();
    size = decompressed.size();
    records_file_offset = 0;
  }
  if (crc != 0) {
    const uint32_t actual = crc_of(records, size);
    if (actual != crc) {
      return fail(e, r.offset, "chunk CRC mismatch" + at_byte(r.offset) + ": stored " + std::to_string(crc) +
                                   ", computed " + std::to_string(actual));
    }
  }
  auto inside = [&](bool ok) {
    if (!ok && kind != Compression::None) {
      e.what = "Chunk" + at_byte(r.offset) + ", in its decompressed records: " + e.what;
      e.offset = r.offset;
    }
    return ok;
  };
  info.offset = r.offset;
  info.length = r.end() - r.offset;
  info.compressed_size = records_length;
  Dictionary local = dict;
  uint64_t t_min = 0, t_max = 0;
  for (size_t pos = 0; pos < size;) {
    Record in;
    if (!inside(read_record(records, pos, size, records_file_offset, in, e))) return false;
    switch (static_cast<Opcode>(in.op)) {
      case Opcode::kSchema: {
        Schema s;
        if (!inside(parse_schema(in, s, e) && local.add_schema(s, in.offset, e))) return false;
        break;
      }
      case Opcode::kChannel: {
        ChannelInfo ch;
        if (!inside(parse_channel(in, ch, e) && local.add_channel(ch, in.offset, e))) return false;
        break;
      }
      case Opcode::kMessage: {
        Message m;
        if (!inside(parse_message(in, m, e))) return false;
        if (local.channels.count(m.channel_id) == 0) {
          return inside(fail(e, in.offset, "Message" + at_byte(in.offset) + " on unknown channel " +
                                               std::to_string(m.channel_id)));
        }
        if (out.messages.empty() || m.log_time_ns < t_min) t_min = m.log_time_ns;
        if (out.messages.empty() || m.log_time_ns > t_max) t_max = m.log_time_ns;
        out.message_at[pos] = {m.channel_id, m.log_time_ns};
        out.channels_used.insert(m.channel_id);
        out.messages.push_back(std::move(m));
        break;
      }
      default:
        return inside(fail(e, in.offset, std::string("unexpected ") + op_name(in.op) + " record inside the chunk" +
                                             at_byte(in.offset)));
    }
    pos = static_cast<size_t>(in.end() - records_file_offset);
  }
  if (t_min != info.start_time || t_max != info.end_time) {
    return fail(e, r.offset, "Chunk" + at_byte(r.offset) + ": message time range [" + std::to_string(t_min) + ", " +
                                 std::to_string(t_max) + "] != header [" + std::to_string(info.start_time) + ", " +
                                 std::to_string(info.end_time) + "]");
  }
  dict = std::move(local);
  return true;
}

// Every entry of a message index must point at a message of its channel with its log time.
bool check_message_index(const Record& r, const MessageIndexRecord& mi, const DecodedChunk& chunk, ReadError& e) {
  for (const auto& [t, off] : mi.entries) {
    auto it = chunk.message_at.find(off);
    if (it == chunk.message_at.end() || it->second.first != mi.channel_id || it->second.second != t) {
      return fail(e, r.offset, "MessageIndex" + at_byte(r.offset) + ": entry (" + std::to_string(t) + ", " +
                                   std::to_string(off) + ") does not match a message of channel " +
                                   std::to_string(mi.channel_id) + " in the chunk" + at_byte(chunk.info.offset));
    }
  }
  size_t on_channel = 0;
  for (const auto& [off, what] : chunk.message_at) on_channel += what.first == mi.channel_id ? 1 : 0;
  if (on_channel != mi.entries.size()) {
    return fail(e, r.offset, "MessageIndex" + at_byte(r.offset) + " lists " + std::to_string(mi.entries.size()) +
                                 " messages of channel " + std::to_string(mi.channel_id) + ", the chunk holds " +
                                 std::to_string(on_channel));
  }
  return true;
}

// A decoded chunk's messages go to `out`; the chunk is counted by its compression.
void commit_chunk(DecodedChunk& c, LogContents& out) {
  for (auto& m : c.messages) out.messages.push_back(std::move(m));
  c.messages.clear();
  ++out.chunk_compression[c.info.compression];
}

void finish(const Dictionary& dict, LogContents& out) {
  out.schemas.clear();
  out.channels.clear();
  for (const auto& [id, s] : dict.schemas) out.schemas.push_back(s);
  for (const auto& [id, ch] : dict.channels) out.channels.push_back(ch);
}

bool check_statistics(const Statistics& s, const std::vector<Message>& messages, size_t chunks, ReadError& e,
                      uint64_t offset) {
  if (!s.present) return true;
  if (s.message_count != messages.size()) {
    return fail(e, offset, "Statistics: message_count " + std::to_string(s.message_count) + " but the file holds " +
                               std::to_string(messages.size()));
  }
  if (s.chunk_count != chunks) {
    return fail(e, offset, "Statistics: chunk_count " + std::to_string(s.chunk_count) + " but the file holds " +
                               std::to_string(chunks));
  }
  if (s.channel_message_counts.empty()) return true;
  std::map<uint16_t, uint64_t> actual;
  for (const auto& m : messages) ++actual[m.channel_id];
  for (const auto& [ch, n] : actual) {
    auto it = s.channel_message_counts.find(ch);
    if (it == s.channel_message_counts.end() || it->second != n) {
      return fail(e, offset, "Statistics: channel " + std::to_string(ch) + " count differs from its " +
                                 std::to_string(n) + " messages");
    }
  }
  for (const auto& [ch, n] : s.channel_message_counts) {
    if (n != 0 && actual.count(ch) == 0) {
      return fail(e, offset, "Statistics: channel " + std::to_string(ch) + " has no messages but a count of " +
                                 std::to_string(n));
    }
  }
  return true;
}

bool same_chunk(const ChunkIndexRecord& ci, const ChunkInfo& c, const std::map<uint16_t, uint64_t>& mi_offsets,
                uint64_t mi_length) {
  return ci.chunk_offset == c.offset && ci.chunk_length == c.length && ci.start_time == c.start_time &&
         ci.end_time == c.end_time && ci.compression == c.compression && ci.compressed_size == c.compressed_size &&
         ci.uncompressed_size == c.uncompressed_size &&
         (ci.message_index_offsets.empty() || (ci.message_index_offsets == mi_offsets && ci.message_index_length == mi_length));
}

// Checks that each SummaryOffset group lies in the summary and holds only its opcode.
bool check_summary_offset(const Bytes& f, const Record& r, uint64_t summary_start, uint64_t summary_end, ReadError& e) {
  ByteCursor c = r.cursor();
  uint8_t op = 0;
  uint64_t start = 0, length = 0;
  if (!c.u8(op) || !c.u64(start) || !c.u64(length)) return bad_field(e, r, "a field");
  if (start < summary_start || start > summary_end || length > summary_end - start) {
    return fail(e, r.offset, "SummaryOffset" + at_byte(r.offset) + ": group outside the summary section");
  }
  for (uint64_t pos = start; pos < start + length;) {
    Record g;
    if (!read_record(f.data(), static_cast<size_t>(pos), static_cast<size_t>(start + length), 0, g, e)) return false;
    if (g.op != op) {
      return fail(e, r.offset, "SummaryOffset" + at_byte(r.offset) + ": group of " + op_name(op) + " holds a " +
                                   op_name(g.op) + " record" + at_byte(g.offset));
    }
    pos = g.end();
  }
  return true;
}

// The summary section, the summary offset section and the footer, as the one parser both the
// in-order scan and the indexed reader use. What it checks needs nothing from the data section.
struct Summary {
  std::vector<std::pair<Schema, uint64_t>> schemas;  // with the offset of each record
  std::vector<std::pair<ChannelInfo, uint64_t>> channels;
  std::vector<ChunkIndexRecord> chunk_indexes;
  Statistics stats;
  uint64_t stats_offset = 0;
  uint64_t footer_offset = 0;
};

// Walks the records from `start` (right after DataEnd) to the Footer, which must be followed by
// the trailing magic and the end of the file: summary records first, then SummaryOffset records.
// The Footer's summary_start / summary_offset_start must point at the first of each (0 if none),
// its CRC must match, each SummaryOffset group must hold only its opcode, and there is at most
// one Statistics record. If the file ends with a footer, its CRC is checked before anything
// else, so damage to the summary is reported as a CRC mismatch, not as whatever record the
// damage made; a cut file has no footer there, and the walk reports where it ends.
bool parse_summary(const Bytes& f, uint64_t start, Summary& s, ReadError& e) {
  const size_t size = f.size();
  const size_t footer_size = kRecordPrefixSize + kFooterContentSize;
  if (size >= start + footer_size + kMagicSize &&
      std::equal(kMagic, kMagic + kMagicSize, f.end() - static_cast<std::ptrdiff_t>(kMagicSize),
                 [](char a, uint8_t b) { return static_cast<uint8_t>(a) == b; })) {
    const uint64_t at = size - kMagicSize - footer_size;
    Record r;
    Footer footer;
    ReadError ignored;  // anything wrong here is reported by the walk below
    if (read_record(f.data(), static_cast<size_t>(at), size - kMagicSize, 0, r, ignored) &&
        r.op == static_cast<uint8_t>(Opcode::kFooter) && parse_footer(r, footer, ignored) && footer.summary_crc != 0) {
      const uint64_t from =
          footer.summary_start ? footer.summary_start : (footer.summary_offset_start ? footer.summary_offset_start : at);
      // A `from` outside [start, footer] cannot match the records the walk finds: reported there.
      if (from >= start && from <= at &&
          crc_of(f.data() + from, static_cast<size_t>(at + kRecordPrefixSize + 16 - from)) != footer.summary_crc) {
        return fail(e, at, "summary CRC mismatch (Footer" + at_byte(at) + ")");
      }
    }
  }
  uint64_t first_summary = 0, first_offset_record = 0;
  std::vector<Record> records, offset_records;
  Record r;
  for (uint64_t pos = start;;) {
    if (!read_record(f.data(), static_cast<size_t>(pos), size, 0, r, e)) return false;
    const Opcode op = static_cast<Opcode>(r.op);
    if (op == Opcode::kFooter) break;
    if (op == Opcode::kSummaryOffset) {
      if (first_offset_record == 0) first_offset_record = r.offset;
      offset_records.push_back(r);
    } else {
      if (first_offset_record != 0) {
        return fail(e, r.offset, std::string(op_name(r.op)) + " record" + at_byte(r.offset) + " after the summary offsets");
      }
      if (first_summary == 0) first_summary = r.offset;
      records.push_back(r);
    }
    pos = r.end();
  }
  Footer footer;
  if (!parse_footer(r, footer, e)) return false;
  s.footer_offset = r.offset;
  if (r.end() + kMagicSize != size ||
      !std::equal(kMagic, kMagic + kMagicSize, f.begin() + static_cast<std::ptrdiff_t>(r.end()),
                  [](char a, uint8_t b) { return static_cast<uint8_t>(a) == b; })) {
    if (r.end() + kMagicSize > size) {
      return fail(e, r.end(), "truncated record" + at_byte(r.end()) + ": need " + std::to_string(kMagicSize) +
                                  " bytes of trailing magic, " + std::to_string(size - r.end()) + " left");
    }
    return fail(e, r.end(), "expected trailing magic and end of file" + at_byte(r.end()));
  }
  if (footer.summary_start != first_summary) {
    return fail(e, s.footer_offset, "Footer summary_start " + std::to_string(footer.summary_start) +
                                        " != first summary record" + at_byte(first_summary));
  }
  if (footer.summary_offset_start != first_offset_record) {
    return fail(e, s.footer_offset, "Footer summary_offset_start " + std::to_string(footer.summary_offset_start) +
                                        " != first SummaryOffset record" + at_byte(first_offset_record));
  }
  // The CRC was checked above: this footer is the one at the end of the file, and its offsets
  // were just found to be those of the first records, as the check assumed.
  for (const Record& rec : records) {
    switch (static_cast<Opcode>(rec.op)) {
      case Opcode::kSchema: {
        Schema schema;
        if (!parse_schema(rec, schema, e)) return false;
        s.schemas.emplace_back(std::move(schema), rec.offset);
        break;
      }
      case Opcode::kChannel: {
        ChannelInfo ch;
        if (!parse_channel(rec, ch, e)) return false;
        s.channels.emplace_back(std::move(ch), rec.offset);
        break;
      }
      case Opcode::kChunkIndex: {
        ChunkIndexRecord ci;
        if (!parse_chunk_index(rec, ci, e)) return false;
        s.chunk_indexes.push_back(std::move(ci));
        break;
      }
      case Opcode::kStatistics:
        if (s.stats.present) return fail(e, rec.offset, "second Statistics record" + at_byte(rec.offset));
        if (!parse_statistics(rec, s.stats, e)) return false;
        s.stats_offset = rec.offset;
        break;
      case Opcode::kAttachmentIndex:
      case Opcode::kMetadataIndex:
        break;  // not produced by our writer; allowed by the format
      default:
        if (rec.op < 0x80) {
          return fail(e, rec.offset, std::string("unexpected ") + op_name(rec.op) + " record in the summary" +
                                         at_byte(rec.offset));
        }
        break;  // application extension: skip
    }
  }
  const uint64_t summary_end = first_offset_record ? first_offset_record : s.footer_offset;
  for (const Record& so : offset_records) {
    if (!check_summary_offset(f, so, start, summary_end, e)) return false;
  }
  return true;
}

// The in-order scan shared by read_log and read_log_streaming. Messages, schemas and channels are
// committed to `out`/`dict` record by record (chunks atomically), so on failure they hold exactly
// what came before the problem. After DataEnd, parse_summary() and the checks of the summary
// against what the data section held.
bool scan(const Bytes& f, LogContents& out, Dictionary& dict, ReadError& e) {
  const size_t size = f.size();
  if (size < kMagicSize) {
    return fail(e, 0, "truncated record at byte 0: need " + std::to_string(kMagicSize) + " bytes of magic, " +
                          std::to_string(size) + " left");
  }
  if (!std::equal(kMagic, kMagic + kMagicSize, f.begin(), [](char a, uint8_t b) { return static_cast<uint8_t>(a) == b; })) {
    return fail(e, 0, "bad magic at byte 0: not an MCAP version 0 file");
  }
  Record r;
  if (!read_record(f.data(), kMagicSize, size, 0, r, e)) return false;
  if (r.op != static_cast<uint8_t>(Opcode::kHeader)) {
    return fail(e, r.offset, std::string("expected Header record") + at_byte(r.offset) + ", found " + op_name(r.op));
  }
  {
    ByteCursor c = r.cursor();
    std::string profile, library;
    if (!c.str(profile) || !c.str(library)) return bad_field(e, r, "profile/library");
  }

  // Data section.
  std::vector<ChunkInfo> chunks;
  std::vector<std::map<uint16_t, uint64_t>> chunk_mi_offsets;
  std::vector<uint64_t> chunk_mi_length;
  bool after_chunk = false;  // only MessageIndex records so far since the last chunk
  DecodedChunk last;
  auto close_index_run = [&](uint64_t at) {
    if (!after_chunk) return true;
    after_chunk = false;
    const auto& offs = chunk_mi_offsets.back();
    if (offs.empty()) return true;  // no indexing is allowed
    for (uint16_t ch : last.channels_used) {
      if (offs.count(ch) == 0) {
        return fail(e, at, "no MessageIndex for channel " + std::to_string(ch) + " after the chunk" +
                               at_byte(last.info.offset));
      }
    }
    return true;
  };
  uint64_t pos = r.end();
  for (;;) {
    if (!read_record(f.data(), static_cast<size_t>(pos), size, 0, r, e)) return false;
    const Opcode op = static_cast<Opcode>(r.op);
    if (op != Opcode::kMessageIndex && !close_index_run(r.offset)) return false;
    if (op == Opcode::kDataEnd) break;
    switch (op) {
      case Opcode::kSchema: {
        Schema s;
        if (!parse_schema(r, s, e) || !dict.add_schema(s, r.offset, e)) return false;
        break;
      }
      case Opcode::kChannel: {
        ChannelInfo ch;
        if (!parse_channel(r, ch, e) || !dict.add_channel(ch, r.offset, e)) return false;
        break;
      }
      case Opcode::kMessage: {
        Message m;
        if (!parse_message(r, m, e)) return false;
        if (dict.channels.count(m.channel_id) == 0) {
          return fail(e, r.offset, "Message" + at_byte(r.offset) + " on unknown channel " + std::to_string(m.channel_id));
        }
        out.messages.push_back(std::move(m));
        break;
      }
      case Opcode::kChunk: {
        DecodedChunk c;
        if (!decode_chunk(r, dict, c, e)) return false;
        commit_chunk(c, out);
        last = std::move(c);
        chunks.push_back(last.info);
        chunk_mi_offsets.emplace_back();
        chunk_mi_length.push_back(0);
        after_chunk = true;
        break;
      }
      case Opcode::kMessageIndex: {
        if (!after_chunk) return fail(e, r.offset, "MessageIndex" + at_byte(r.offset) + " does not follow a chunk");
        MessageIndexRecord mi;
        if (!parse_message_index(r, mi, e) || !check_message_index(r, mi, last, e)) return false;
        if (!chunk_mi_offsets.back().emplace(mi.channel_id, r.offset).second) {
          return fail(e, r.offset, "second MessageIndex for channel " + std::to_string(mi.channel_id) + at_byte(r.offset));
        }
        chunk_mi_length.back() += r.end() - r.offset;
        break;
      }
      case Opcode::kAttachment:
      case Opcode::kMetadata:
        break;  // not produced by our writer; allowed by the format
      default:
        if (r.op < 0x80) {
          return fail(e, r.offset, std::string("unexpected ") + op_name(r.op) + " record in the data section" +
                                       at_byte(r.offset));
        }
        break;  // application extension: skip
    }
    pos = r.end();
  }
  {  // DataEnd: CRC of every byte before it (from the leading magic, as the reference writers do).
    ByteCursor c = r.cursor();
    uint32_t crc = 0;
    if (!c.u32(crc)) return bad_field(e, r, "data_section_crc");
    if (crc != 0 && crc != crc_of(f.data(), static_cast<size_t>(r.offset))) {
      return fail(e, r.offset, "data section CRC mismatch" + at_byte(r.offset));
    }
  }

  // Summary, checked against the data section: a copy of each schema and channel seen there, one
  // ChunkIndex per chunk that matches it, statistics that count what was read.
  const uint64_t summary_start = r.end();
  Summary summary;
  if (!parse_summary(f, summary_start, summary, e)) return false;
  for (const auto& [s, offset] : summary.schemas) {
    auto it = dict.schemas.find(s.id);
    if (it == dict.schemas.end() || !(it->second == s)) {
      return fail(e, offset, "summary Schema " + std::to_string(s.id) + at_byte(offset) + " is not in the data section");
    }
  }
  std::set<uint16_t> summary_channels;
  for (const auto& [ch, offset] : summary.channels) {
    auto it = dict.channels.find(ch.id);
    if (it == dict.channels.end() || !(it->second == ch)) {
      return fail(e, offset, "summary Channel " + std::to_string(ch.id) + at_byte(offset) + " is not in the data section");
    }
    summary_channels.insert(ch.id);
  }
  const auto& chunk_indexes = summary.chunk_indexes;
  if (!chunk_indexes.empty()) {
    if (chunk_indexes.size() != chunks.size()) {
      return fail(e, chunk_indexes.front().offset, "summary has " + std::to_string(chunk_indexes.size()) +
                                                       " ChunkIndex records for " + std::to_string(chunks.size()) + " chunks");
    }
    for (size_t i = 0; i < chunks.size(); ++i) {
      if (!same_chunk(chunk_indexes[i], chunks[i], chunk_mi_offsets[i], chunk_mi_length[i])) {
        return fail(e, chunk_indexes[i].offset, "ChunkIndex" + at_byte(chunk_indexes[i].offset) +
                                                    " does not match the chunk" + at_byte(chunks[i].offset));
      }
    }
  }
  if (!chunk_indexes.empty() || !summary.stats.channel_message_counts.empty()) {
    for (const auto& [id, ch] : dict.channels) {
      if (summary_channels.count(id) == 0) {
        return fail(e, summary_start, "summary lacks a copy of Channel " + std::to_string(id));
      }
    }
  }
  if (!check_statistics(summary.stats, out.messages, chunks.size(), e, summary.stats_offset)) return false;
  out.statistics = summary.stats;
  out.complete = true;
  return true;
}

}  // namespace

bool read_log(const std::string& path, LogContents& out, ReadError& error) {
  out = LogContents{};
  error = ReadError{};
  Bytes f;
  if (!load_file(path, f, error)) return false;
  return read_log(f, out, error);
}

LogContents read_log_streaming(const std::string& path, ReadError& stopped_at) {
  stopped_at = ReadError{};
  Bytes f;
  if (!load_file(path, f, stopped_at)) return LogContents{};
  return read_log_streaming(f, stopped_at);
}

bool read_log_indexed(const std::string& path, LogContents& out, ReadError& e) {
  out = LogContents{};
  e = ReadError{};
  Bytes f;
  if (!load_file(path, f, e)) return false;
  return read_log_indexed(f, out, e);
}

bool read_log(const Bytes& f, LogContents& out, ReadError& error) {
  out = LogContents{};
  error = ReadError{};
  Dictionary dict;
  const bool ok = scan(f, out, dict, error);
  finish(dict, out);
  return ok;
}

LogContents read_log_streaming(const Bytes& f, ReadError& stopped_at) {
  LogContents out;
  stopped_at = ReadError{};
  Dictionary dict;
  scan(f, out, dict, stopped_at);
  finish(dict, out);
  return out;
}

bool read_log_indexed(const Bytes& f, LogContents& out, ReadError& e) {
  out = LogContents{};
  e = ReadError{};
  const size_t size = f.size();
  const size_t footer_size = kRecordPrefixSize + kFooterContentSize;
  auto magic_at = [&](size_t at) {
    return std::equal(kMagic, kMagic + kMagicSize, f.begin() + static_cast<std::ptrdiff_t>(at),
                      [](char a, uint8_t b) { return static_cast<uint8_t>(a) == b; });
  };
  if (size < 2 * kMagicSize + footer_size) {
    return fail(e, 0, "truncated record at byte 0: need at least " + std::to_string(2 * kMagicSize + footer_size) +
                          " bytes, " + std::to_string(size) + " left");
  }
  if (!magic_at(0)) return fail(e, 0, "bad magic at byte 0: not an MCAP version 0 file");
  if (!magic_at(size - kMagicSize)) return fail(e, size - kMagicSize, "bad trailing magic at byte " + std::to_string(size - kMagicSize));
  // The footer is found from the end of the file; it says where the summary starts.
  const uint64_t footer_offset = size - kMagicSize - footer_size;
  Record r;
  if (!read_record(f.data(), static_cast<size_t>(footer_offset), size - kMagicSize, 0, r, e)) return false;
  Footer footer;
  if (r.op != static_cast<uint8_t>(Opcode::kFooter)) return fail(e, footer_offset, "no Footer" + at_byte(footer_offset));
  if (!parse_footer(r, footer, e)) return false;
  if (footer.summary_start == 0) return fail(e, footer_offset, "Footer" + at_byte(footer_offset) + ": no summary section");
  const uint64_t summary_end = footer.summary_offset_start ? footer.summary_offset_start : footer_offset;
  if (footer.summary_start < kMagicSize + kRecordPrefixSize + 4 || footer.summary_start > summary_end ||
      summary_end > footer_offset) {
    return fail(e, footer_offset, "Footer" + at_byte(footer_offset) + ": summary offsets out of range");
  }
  Summary summary;  // its walk ends at this footer: parse_summary() requires the magic and EOF after it
  if (!parse_summary(f, footer.summary_start, summary, e)) return false;
  // Header, and DataEnd right before the summary (its CRC covers the data section).
  if (!read_record(f.data(), kMagicSize, static_cast<size_t>(footer.summary_start), 0, r, e)) return false;
  if (r.op != static_cast<uint8_t>(Opcode::kHeader)) return fail(e, kMagicSize, "expected Header record at byte 8");
  const uint64_t data_end_offset = footer.summary_start - kRecordPrefixSize - 4;
  if (!read_record(f.data(), static_cast<size_t>(data_end_offset), static_cast<size_t>(footer.summary_start), 0, r, e) ||
      r.op != static_cast<uint8_t>(Opcode::kDataEnd)) {
    return fail(e, data_end_offset, "no DataEnd record right before the summary" + at_byte(data_end_offset));
  }
  uint32_t data_crc = 0;  // checked last, so a damaged chunk is reported as such
  {
    ByteCursor c = r.cursor();
    c.u32(data_crc);
  }

  // Schemas and channels come from the summary; chunks are read through their indexes.
  Dictionary dict;
  for (const auto& [s, offset] : summary.schemas) {
    if (!dict.add_schema(s, offset, e)) return false;
  }
  for (const auto& [ch, offset] : summary.channels) {
    if (!dict.add_channel(ch, offset, e)) return false;
  }
  std::vector<ChunkIndexRecord>& chunk_indexes = summary.chunk_indexes;
  std::sort(chunk_indexes.begin(), chunk_indexes.end(),
            [](const ChunkIndexRecord& a, const ChunkIndexRecord& b) { return a.chunk_offset < b.chunk_offset; });
  uint64_t previous_end = kMagicSize;
  for (const auto& ci : chunk_indexes) {
    const uint64_t limit = data_end_offset;
    if (ci.chunk_offset < previous_end || ci.chunk_offset > limit || ci.chunk_length > limit - ci.chunk_offset ||
        ci.message_index_length > limit - ci.chunk_offset - ci.chunk_length) {
      return fail(e, ci.offset, "ChunkIndex" + at_byte(ci.offset) + " points outside the data section or overlaps");
    }
    previous_end = ci.chunk_offset + ci.chunk_length + ci.message_index_length;
    if (!read_record(f.data(), static_cast<size_t>(ci.chunk_offset), static_cast<size_t>(ci.chunk_offset + ci.chunk_length), 0, r,
                     e)) {
      return false;
    }
    if (r.op != static_cast<uint8_t>(Opcode::kChunk) || r.end() != ci.chunk_offset + ci.chunk_length) {
      return fail(e, ci.chunk_offset, "ChunkIndex" + at_byte(ci.offset) + " does not point at a chunk of its length" +
                                          at_byte(ci.chunk_offset));
    }
    DecodedChunk c;
    if (!decode_chunk(r, dict, c, e)) return false;
    if (!same_chunk(ci, c.info, ci.message_index_offsets, ci.message_index_length)) {
      return fail(e, ci.offset, "ChunkIndex" + at_byte(ci.offset) + " does not match the chunk" + at_byte(c.info.offset));
    }
    const uint64_t mi_begin = ci.chunk_offset + ci.chunk_length;
    const uint64_t mi_end = mi_begin + ci.message_index_length;
    for (const auto& [ch, off] : ci.message_index_offsets) {
      if (off < mi_begin || off >= mi_end) {
        return fail(e, ci.offset, "ChunkIndex" + at_byte(ci.offset) + ": message index offset " + std::to_string(off) +
                                      " outside the chunk's message indexes");
      }
      if (!read_record(f.data(), static_cast<size_t>(off), static_cast<size_t>(mi_end), 0, r, e)) return false;
      MessageIndexRecord mi;
      if (r.op != static_cast<uint8_t>(Opcode::kMessageIndex)) {
        return fail(e, off, "expected MessageIndex" + at_byte(off) + ", found " + op_name(r.op));
      }
      if (!parse_message_index(r, mi, e) || !check_message_index(r, mi, c, e)) return false;
      if (mi.channel_id != ch) return fail(e, off, "MessageIndex" + at_byte(off) + " is for another channel");
    }
    if (!ci.message_index_offsets.empty()) {
      for (uint16_t ch : c.channels_used) {
        if (ci.message_index_offsets.count(ch) == 0) {
          return fail(e, ci.offset, "ChunkIndex" + at_byte(ci.offset) + " has no message index for channel " + std::to_string(ch));
        }
      }
    }
    commit_chunk(c, out);
  }
  if (!check_statistics(summary.stats, out.messages, chunk_indexes.size(), e, summary.stats_offset)) return false;
  if (data_crc != 0 && data_crc != crc_of(f.data(), static_cast<size_t>(data_end_offset))) {
    return fail(e, data_end_offset, "data section CRC mismatch" + at_byte(data_end_offset));
  }
  out.statistics = summary.stats;
  finish(dict, out);
  out.complete = true;
  return true;
}

}  // namespace swiftlet::mcap
