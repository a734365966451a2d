// SPDX-License-Identifier: Apache-2.0
// MCAP (format version 0) record opcodes and little-endian (de)serialization shared by the writer
// and the readers, from the public MCAP specification. Every record is <opcode u8><length u64>
// <content>; strings/arrays/maps carry a u32 byte length. ByteCursor never reads past its span,
// so lengths taken from a file can be checked before anything is allocated.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace swiftlet::mcap {

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr size_t kMagicSize = sizeof(kMagic);
inline constexpr size_t kRecordPrefixSize = 9;  // opcode + u64 content length
inline constexpr size_t kFooterContentSize = 8 + 8 + 4;
inline constexpr size_t kMessageFixedSize = 2 + 4 + 8 + 8;

// Appends little-endian fields to a byte string (records are built in memory, then written once).
class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void bytes(std::string_view b) { out_.append(b.data(), b.size()); }
  void str(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    bytes(s);
  }
  // Starts a record; returns the position of its length field for end_record().
  size_t begin_record(Opcode op) {
    u8(static_cast<uint8_t>(op));
    const size_t at = out_.size();
    u64(0);
    return at;
  }
  void end_record(size_t length_at) { patch_u64(length_at, out_.size() - length_at - 8); }
  void patch_u32(size_t at, uint32_t v) { patch(at, v, 4); }
  void patch_u64(size_t at, uint64_t v) { patch(at, v, 8); }
  size_t size() const { return out_.size(); }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void patch(size_t at, uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_[at + static_cast<size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
  }
  std::string& out_;
};

// Bounds-checked little-endian reader over [data, data + size). Every getter returns false (and
// leaves the value untouched) when the span does not hold enough bytes.
class ByteCursor {
 public:
  ByteCursor(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t pos() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  bool u8(uint8_t& v) { return fixed(v, 1); }
  bool u16(uint16_t& v) { return fixed(v, 2); }
  bool u32(uint32_t& v) { return fixed(v, 4); }
  bool u64(uint64_t& v) { return fixed(v, 8); }
  // A u32-length-prefixed string; the length is checked against what is left before copying.
  bool str(std::string& s) {
    uint32_t n = 0;
    const size_t start = pos_;
    if (!u32(n) || n > remaining()) {
      pos_ = start;
      return false;
    }
    s.assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  bool skip(uint64_t n) {
    if (n > remaining()) return false;
    pos_ += static_cast<size_t>(n);
    return true;
  }
  const uint8_t* here() const { return data_ + pos_; }

 private:
  template <class T>
  bool fixed(T& v, int n) {
    if (remaining() < static_cast<size_t>(n)) return false;
    uint64_t acc = 0;
    for (int i = 0; i < n; ++i) acc |= static_cast<uint64_t>(data_[pos_ + static_cast<size_t>(i)]) << (8 * i);
    v = static_cast<T>(acc);
    pos_ += static_cast<size_t>(n);
    return true;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace swiftlet::mcap
