// SPDX-License-Identifier: Apache-2.0
#include "drivers/mavlink/signing.hpp"

#include <cstring>

#include <sodium.h>

namespace swiftlet::drivers::mavlink {

namespace {

constexpr int64_t kEpoch2015_s = 1420070400;
constexpr uint64_t kOneMinute = 6'000'000;  // in 10 µs units

uint64_t read_u48(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 5; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void write_u48(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 6; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

void ensure_sodium() {
  // Idempotent and thread-safe; SHA-256 needs nothing from it, but the library asks for it first.
  [[maybe_unused]] static const int once = sodium_init();
}

}  // namespace

SigningKey key_from_passphrase(std::string_view passphrase) {
  ensure_sodium();
  SigningKey key{};
  crypto_hash_sha256(key.data(), reinterpret_cast<const unsigned char*>(passphrase.data()), passphrase.size());
  return key;
}

uint64_t signing_timestamp(int64_t unix_ns) {
  const int64_t units = unix_ns / 10'000 - kEpoch2015_s * 100'000;
  return units > 0 ? static_cast<uint64_t>(units) : 0;
}

std::array<uint8_t, 6> compute_signature(const SigningKey& key, std::span<const uint8_t> signed_part) {
  crypto_hash_sha256_state st;
  crypto_hash_sha256_init(&st);
  crypto_hash_sha256_update(&st, key.data(), key.size());
  crypto_hash_sha256_update(&st, signed_part.data(), signed_part.size());
  std::array<uint8_t, crypto_hash_sha256_BYTES> digest{};
  crypto_hash_sha256_final(&st, digest.data());
  std::array<uint8_t, 6> sig{};
  std::memcpy(sig.data(), digest.data(), sig.size());
  return sig;
}

Signer::Signer(const SigningKey& key, uint8_t link_id) : key_(key), link_id_(link_id) { ensure_sodium(); }

void Signer::sign(std::span<uint8_t> frame, int64_t unix_ns) {
  const uint64_t now = signing_timestamp(unix_ns);
  last_ = now > last_ ? now : last_ + 1;
  uint8_t* block = frame.data() + frame.size() - kSignatureBlock;
  block[0] = link_id_;
  write_u48(block + 1, last_);
  const auto sig = compute_signature(key_, frame.first(frame.size() - 6));
  std::memcpy(block + 7, sig.data(), sig.size());
}

Verifier::Verifier(const SigningKey& key) : key_(key) { ensure_sodium(); }

Verifier::Result Verifier::check(std::span<const uint8_t> frame) {
  if (frame.size() < 12 + kSignatureBlock || (frame[2] & 0x01) == 0) return Result::Unsigned;
  const uint8_t* block = frame.data() + frame.size() - kSignatureBlock;
  const auto expected = compute_signature(key_, frame.first(frame.size() - 6));
  // Constant time: the comparison must not tell an attacker how many bytes were right.
  if (sodium_memcmp(expected.data(), block + 7, expected.size()) != 0) return Result::BadSignature;
  const uint8_t sysid = frame[5], compid = frame[6], link_id = block[0];
  const uint64_t ts = read_u48(block + 1);
  for (size_t i = 0; i < n_streams_; ++i) {
    Stream& s = streams_[i];
    if (s.sysid == sysid && s.compid == compid && s.link_id == link_id) {
      if (ts <= s.last) return Result::Replayed;
      s.last = ts;
      return Result::Ok;
    }
  }
  if (now_ > kOneMinute && ts < now_ - kOneMinute) return Result::Stale;
  if (n_streams_ == kMaxStreams) return Result::TooManyStreams;
  streams_[n_streams_++] = {sysid, compid, link_id, ts};
  return Result::Ok;
}

const char* to_string(Verifier::Result r) {
  switch (r) {
    case Verifier::Result::Ok: return "ok";
    case Verifier::Result::Unsigned: return "unsigned";
    case Verifier::Result::BadSignature: return "bad signature";
    case Verifier::Result::Replayed: return "replayed";
    case Verifier::Result::Stale: return "stale";
    case Verifier::Result::TooManyStreams: return "too many streams";
  }
  return "?";
}

}  // namespace swiftlet::drivers::mavlink
