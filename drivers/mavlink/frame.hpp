// SPDX-License-Identifier: Apache-2.0
// MAVLink 2 frames (serialization.md): STX 0xFD, len, incompat_flags, compat_flags, seq, sysid,
// compid, 24-bit msgid, the payload, CRC-16/MCRF4XX over bytes 1..9+len then CRC_EXTRA, and, when
// incompat bit 0x01 is set, the 13-byte signature block (signing.hpp).
//
// Parser: bytes in (any split: serial reads, UDP datagrams), frames out, allocation-free and
// never throwing, fit for a fuzzer (a byte span in). It resynchronizes on garbage one byte at a
// time: a candidate that fails (unknown incompat bit, unknown message id, bad CRC) drops only its
// STX, so a valid frame that starts inside garbage, even inside a false candidate, is still found.
// Everything it rejects is counted. With a Verifier it passes only signed frames whose signature
// checks and whose timestamp is newer than the last on their stream.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/mavlink/registry.hpp"
#include "drivers/mavlink/signing.hpp"
#include "drivers/mavlink/wire.hpp"

namespace swiftlet::drivers::mavlink {

inline constexpr uint8_t kStx = 0xFD;
inline constexpr size_t kHeaderLength = 10;
inline constexpr size_t kCrcLength = 2;
inline constexpr size_t kMaxFrame = kHeaderLength + kMaxPayload + kCrcLength + kSignatureBlock;  // 280
inline constexpr uint8_t kIncompatSigned = 0x01;

struct Frame {
  uint8_t seq = 0, sysid = 0, compid = 0;
  uint8_t incompat_flags = 0, compat_flags = 0;
  uint32_t msgid = 0;
  uint8_t len = 0;                             // payload bytes on the wire (truncated)
  std::array<uint8_t, kMaxPayload> payload{};  // zeros beyond len
  uint8_t link_id = 0;                         // signed frames: as received
  uint64_t timestamp = 0;
  bool is_signed() const { return (incompat_flags & kIncompatSigned) != 0; }
};

template <class M> Frame make_frame(const M& m, uint8_t seq, uint8_t sysid, uint8_t compid) {
  Frame f;
  f.seq = seq;
  f.sysid = sysid;
  f.compid = compid;
  f.msgid = M::kId;
  f.len = static_cast<uint8_t>(encode_payload(m, std::span<uint8_t, kMaxPayload>(f.payload)));
  return f;
}

// The message a frame holds, when it is an M.
template <class M> bool decode(const Frame& f, M& out) {
  if (f.msgid != M::kId) return false;
  decode_payload(std::span<const uint8_t>(f.payload.data(), f.len), out);
  return true;
}

// Writes f as it goes on the wire; signs it when `signer` is given (sets the signed flag, the
// signer's link id and a fresh timestamp from unix_ns). Returns the frame's length, 0 for a
// message id this codec does not know (its CRC_EXTRA is unknown).
size_t serialize(const Frame& f, std::span<uint8_t, kMaxFrame> out, Signer* signer = nullptr, int64_t unix_ns = 0);

class Parser {
 public:
  struct Stats {
    uint64_t frames = 0;               // delivered
    uint64_t bad_crc = 0;              // candidates (STX, length) whose CRC failed
    uint64_t unknown_msgid = 0;        // candidates with a message id we cannot check
    uint64_t unknown_incompat = 0;     // candidates with an incompat flag we do not implement
    uint64_t unsigned_rejected = 0;    // valid frames without a signature (signing required)
    uint64_t bad_signature = 0;
    uint64_t replayed = 0;             // not newer than the last on their stream, or stale
    uint64_t bytes_skipped = 0;        // bytes dropped while resynchronizing
  };
  // With `verifier`: signing required.
  explicit Parser(Verifier* verifier = nullptr) : verifier_(verifier) {}

  // Takes as many of `bytes` as fit (at least one frame's worth once next() has drained what it
  // can); returns how many it took.
  size_t push(std::span<const uint8_t> bytes);
  // The next valid frame in what was pushed. `final`: no more bytes follow (end of a datagram or
  // of a file), so a candidate still waiting for its bytes is given up instead of waited for.
  bool next(Frame& out, bool final = false);
  // push + next until `bytes` is consumed; on_frame(const Frame&) for each frame.
  template <class F> void feed(std::span<const uint8_t> bytes, F&& on_frame, bool final = false) {
    Frame f;
    while (!bytes.empty()) {
      bytes = bytes.subspan(push(bytes));
      while (next(f, final && bytes.empty())) on_frame(f);
    }
    if (final) {
      while (next(f, true)) on_frame(f);
    }
  }
  const Stats& stats() const { return stats_; }

 private:
  void drop(size_t n);

  Verifier* verifier_;
  std::array<uint8_t, 2 * kMaxFrame> buf_{};
  size_t size_ = 0;
  Stats stats_;
};

}  // namespace swiftlet::drivers::mavlink
