// SPDX-License-Identifier: Apache-2.0
// MAVLink 2 (drivers/mavlink): the bytes a serial port or a UDP socket could carry, into the
// resynchronizing Parser, whole and in pieces of input-chosen sizes (the same frames must come
// out either way), without and with a Verifier (signing required, a fixed key). Every frame found
// is decoded as every message the registry knows and must survive serialize -> parse unchanged.
// Forged signatures never verify, so the signed path is also fed the frames found, re-signed with
// the key but keeping the link id and timestamp the input chose: each must then pass or be
// rejected as a replay / stale / one stream too many, and never as a bad signature.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <tuple>
#include <vector>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/registry.hpp"
#include "drivers/mavlink/signing.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace swiftlet::drivers::mavlink;

using AllMessages = std::tuple<Heartbeat, SetMode, Attitude, LocalPositionNed, CommandLong, CommandAck, SetAttitudeTarget,
                               AttitudeTarget, HighresImu, Timesync, DistanceSensor, StatusText, Odometry>;
static_assert(std::tuple_size_v<AllMessages> == kMessages.size(), "every message of registry.hpp");

const SigningKey kKey = key_from_passphrase("swiftlet fuzz");
constexpr int64_t kNowNs = 1'735'689'600'000'000'000;  // 2025-01-01: older new streams are stale

bool same(const Frame& a, const Frame& b) {
  return a.seq == b.seq && a.sysid == b.sysid && a.compid == b.compid && a.compat_flags == b.compat_flags &&
         a.msgid == b.msgid && a.len == b.len && a.payload == b.payload;
}

// The frame's payload read as an M; when the frame is an M, re-encoding gives back the payload up
// to the bytes M knows, less the trailing zeros a sender strips.
template <class M> void check_message(const Frame& f) {
  M m;
  decode_payload(std::span<const uint8_t>(f.payload.data(), f.len), m);
  if (f.msgid != M::kId) return;
  FUZZ_CHECK(decode(f, m));
  std::array<uint8_t, kMaxPayload> out{};
  const size_t n = encode_payload(m, std::span<uint8_t, kMaxPayload>(out));
  size_t want = std::min<size_t>(f.len, max_length<M>());
  while (want > 1 && f.payload[want - 1] == 0) --want;
  FUZZ_CHECK(n == std::max<size_t>(want, 1));
  FUZZ_CHECK(std::memcmp(out.data(), f.payload.data(), n) == 0);
}

void decode_all(const Frame& f) {
  std::apply([&](auto... m) { (check_message<decltype(m)>(f), ...); }, AllMessages{});
}

// The frame on the wire (unsigned) parses back as itself, alone.
void round_trip(const Frame& f) {
  std::array<uint8_t, kMaxFrame> wire{};
  const size_t n = serialize(f, wire);
  FUZZ_CHECK(n == kHeaderLength + f.len + kCrcLength);
  Parser p;
  int found = 0;
  p.feed(std::span<const uint8_t>(wire.data(), n), [&](const Frame& g) {
    FUZZ_CHECK(same(f, g) && !g.is_signed());
    ++found;
  }, true);
  FUZZ_CHECK(found == 1);
}

// Piece sizes for the split feed: from the input's first bytes, 1..64.
struct Pieces {
  std::span<const uint8_t> seed;
  size_t i = 0;
  size_t next() { return seed.empty() ? 7 : 1 + seed[i++ % seed.size()] % 64; }
};

template <class F> void feed_in_pieces(Parser& p, std::span<const uint8_t> bytes, Pieces pieces, F&& on_frame) {
  while (!bytes.empty()) {
    const size_t n = std::min(bytes.size(), pieces.next());
    p.feed(bytes.first(n), on_frame, false);
    bytes = bytes.subspan(n);
  }
  p.feed({}, on_frame, true);
}

// f signed with the key, under the link id and timestamp it carries (its seq stands in for a
// link id when it came unsigned).
size_t resign(const Frame& f, std::span<uint8_t, kMaxFrame> out) {
  Signer signer(kKey, 0);
  const size_t n = serialize(f, out, &signer, 0);
  uint8_t* block = out.data() + n - kSignatureBlock;
  block[0] = f.is_signed() ? f.link_id : f.seq;
  const uint64_t ts = f.is_signed() ? f.timestamp : f.sysid;
  for (int i = 0; i < 6; ++i) block[1 + i] = static_cast<uint8_t>(ts >> (8 * i));
  const auto sig = compute_signature(kKey, out.first(n - 6));
  std::memcpy(block + 7, sig.data(), sig.size());
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);

  std::vector<Frame> frames;
  Parser whole;
  whole.feed(bytes, [&](const Frame& f) { frames.push_back(f); }, true);
  FUZZ_CHECK(whole.stats().frames == frames.size());

  size_t k = 0;
  Parser split;
  feed_in_pieces(split, bytes, Pieces{bytes.first(std::min<size_t>(size, 8))}, [&](const Frame& f) {
    FUZZ_CHECK(k < frames.size() && same(f, frames[k]) && f.timestamp == frames[k].timestamp);
    ++k;
  });
  FUZZ_CHECK(k == frames.size());

  for (const Frame& f : frames) {
    decode_all(f);
    round_trip(f);
  }

  // Signing required: what the input says (no forged signature passes) ...
  Verifier verifier(kKey);
  verifier.set_now(kNowNs);
  Parser checked(&verifier);
  checked.feed(bytes, [](const Frame&) {}, true);

  // ... and the frames found, re-signed, back to back: every one is accounted for.
  std::vector<uint8_t> signed_stream;
  for (const Frame& f : frames) {
    std::array<uint8_t, kMaxFrame> wire{};
    const size_t n = resign(f, wire);
    signed_stream.insert(signed_stream.end(), wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(n));
  }
  Verifier verifier2(kKey);
  verifier2.set_now(kNowNs);
  Parser resigned(&verifier2);
  size_t passed = 0;
  feed_in_pieces(resigned, signed_stream, Pieces{bytes.last(std::min<size_t>(size, 8))}, [&](const Frame& f) {
    FUZZ_CHECK(f.is_signed());
    ++passed;
  });
  const Parser::Stats& s = resigned.stats();
  FUZZ_CHECK(s.bad_signature == 0 && s.unsigned_rejected == 0 && s.bad_crc == 0 && s.unknown_msgid == 0 &&
             s.unknown_incompat == 0 && s.bytes_skipped == 0);
  FUZZ_CHECK(passed + s.replayed == frames.size());
  FUZZ_CHECK(verifier2.streams() <= Verifier::kMaxStreams);
  return 0;
}
