// SPDX-License-Identifier: Apache-2.0
// MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html): a signed frame carries
// link_id (1 byte), a 48-bit timestamp in 10 µs units since 2015-01-01 GMT and the first 6 bytes
// of SHA-256(key ‖ header ‖ payload ‖ CRC ‖ link_id ‖ timestamp). The timestamp strictly
// increases per (sysid, compid, link_id) stream; a receiver rejects a frame not newer than the
// last one it accepted on the same stream (replay), and a new stream more than a minute behind
// its own clock. SHA-256 is libsodium's (Debian's libsodium: no allocation, state on the stack).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace swiftlet::drivers::mavlink {

using SigningKey = std::array<uint8_t, 32>;
inline constexpr size_t kSignatureBlock = 13;  // link_id + timestamp(6) + signature(6)

// SHA-256 of a passphrase: how Mission Planner and node-mavlink derive the 32-byte key.
SigningKey key_from_passphrase(std::string_view passphrase);
// Unix time (ns) as a signing timestamp: 10 µs units since 2015-01-01T00:00:00Z.
uint64_t signing_timestamp(int64_t unix_ns);
// The 6-byte signature over `signed_part`: the frame from STX to the timestamp's last byte.
std::array<uint8_t, 6> compute_signature(const SigningKey& key, std::span<const uint8_t> signed_part);

class Signer {
 public:
  Signer(const SigningKey& key, uint8_t link_id);
  // Appends the signature block to a frame whose header already has the signed flag: `frame` is
  // the whole frame, its last 13 bytes the block to fill. The timestamp is the clock's, or one
  // more than the last one when the clock has not moved on (it must strictly increase).
  void sign(std::span<uint8_t> frame, int64_t unix_ns);
  uint64_t last_timestamp() const { return last_; }

 private:
  SigningKey key_;
  uint8_t link_id_;
  uint64_t last_ = 0;
};

class Verifier {
 public:
  enum class Result { Ok, Unsigned, BadSignature, Replayed, Stale, TooManyStreams };
  static constexpr size_t kMaxStreams = 32;
  explicit Verifier(const SigningKey& key);
  // Our clock, for the check on new streams (never set: new streams are accepted at any time).
  void set_now(int64_t unix_ns) { now_ = signing_timestamp(unix_ns); }
  // A whole frame whose CRC checked: signed flag, signature, then its stream's timestamp.
  Result check(std::span<const uint8_t> frame);
  size_t streams() const { return n_streams_; }

 private:
  struct Stream {
    uint8_t sysid = 0, compid = 0, link_id = 0;
    uint64_t last = 0;
  };
  SigningKey key_;
  std::array<Stream, kMaxStreams> streams_{};
  size_t n_streams_ = 0;
  uint64_t now_ = 0;
};

const char* to_string(Verifier::Result r);

}  // namespace swiftlet::drivers::mavlink
