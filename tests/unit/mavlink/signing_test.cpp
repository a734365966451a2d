// SPDX-License-Identifier: Apache-2.0
// Message signing (signing.hpp): a parser that requires signatures passes signed frames with the
// right key once and only once per timestamp, and rejects unsigned, wrongly keyed, replayed and
// stale ones, counting each; a signer's timestamps strictly increase even when its clock stands.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/signing.hpp"
#include "mavlink_test_util.hpp"

namespace swiftlet::drivers::mavlink {
namespace {

using test::serialized;

constexpr int64_t kUnix2026_ns = 1'767'225'600LL * 1'000'000'000LL;

std::vector<uint8_t> signed_command(Signer& signer, uint8_t seq, int64_t t_ns, uint8_t sysid = 255) {
  CommandLong c;
  c.command = mav::kCmdArmDisarm;
  c.param1 = 1.0f;
  c.target_system = 1;
  return serialized(make_frame(c, seq, sysid, 190), &signer, t_ns);
}

size_t accepted(Parser& p, const std::vector<uint8_t>& bytes) {
  size_t n = 0;
  p.feed(bytes, [&](const Frame&) { ++n; }, true);
  return n;
}

TEST(MavlinkSigning, AcceptsTheRightKeyOnceAndRejectsTheRest) {
  const SigningKey key = key_from_passphrase("swiftlet ground link");
  Signer ground(key, 1);
  Verifier verifier(key);
  Parser p(&verifier);
  const auto first = signed_command(ground, 1, kUnix2026_ns);
  const auto second = signed_command(ground, 2, kUnix2026_ns + 1'000'000);
  EXPECT_EQ(accepted(p, first), 1u);
  EXPECT_EQ(accepted(p, second), 1u);
  EXPECT_EQ(accepted(p, first), 0u);  // replayed: not newer than the last on its stream
  EXPECT_EQ(p.stats().replayed, 1u);

  Signer intruder(key_from_passphrase("guess"), 1);
  EXPECT_EQ(accepted(p, signed_command(intruder, 3, kUnix2026_ns + 2'000'000)), 0u);
  EXPECT_EQ(p.stats().bad_signature, 1u);

  CommandLong c;
  c.command = mav::kCmdArmDisarm;
  EXPECT_EQ(accepted(p, serialized(make_frame(c, 4, 255, 190))), 0u);
  EXPECT_EQ(p.stats().unsigned_rejected, 1u);

  // Tampered after signing: the CRC can be fixed up, the signature cannot.
  auto tampered = signed_command(ground, 5, kUnix2026_ns + 3'000'000);
  tampered[kHeaderLength] ^= 1;  // param1
  const uint8_t len = tampered[1];
  uint16_t crc = crc_accumulate(std::span<const uint8_t>(tampered.data() + 1, kHeaderLength - 1 + len), kCrcInit);
  crc = crc_accumulate(find_message(CommandLong::kId)->crc_extra, crc);
  tampered[kHeaderLength + len] = static_cast<uint8_t>(crc);
  tampered[kHeaderLength + len + 1] = static_cast<uint8_t>(crc >> 8);
  EXPECT_EQ(accepted(p, tampered), 0u);
  EXPECT_EQ(p.stats().bad_signature, 2u);
  EXPECT_EQ(p.stats().frames, 2u);
}

TEST(MavlinkSigning, StreamsAreSeparateAndNewOnesMustBeRecent) {
  const SigningKey key = key_from_passphrase("k");
  Verifier verifier(key);
  verifier.set_now(kUnix2026_ns);
  Parser p(&verifier);
  Signer a(key, 1), b(key, 2);
  // Link 2 starts later in time than link 1 has reached: both streams keep their own clocks.
  EXPECT_EQ(accepted(p, signed_command(a, 1, kUnix2026_ns + 5'000'000'000)), 1u);
  EXPECT_EQ(accepted(p, signed_command(b, 1, kUnix2026_ns)), 1u);
  EXPECT_EQ(verifier.streams(), 2u);
  // A new stream two minutes behind our clock: stale.
  Signer old(key, 3);
  EXPECT_EQ(accepted(p, signed_command(old, 1, kUnix2026_ns - 120'000'000'000)), 0u);
  EXPECT_EQ(p.stats().replayed, 1u);
}

TEST(MavlinkSigning, TimestampsStrictlyIncreaseWhenTheClockStands) {
  Signer s(key_from_passphrase("k"), 0);
  const auto f1 = signed_command(s, 1, kUnix2026_ns);
  const uint64_t t1 = s.last_timestamp();
  const auto f2 = signed_command(s, 2, kUnix2026_ns);
  EXPECT_EQ(s.last_timestamp(), t1 + 1);
  EXPECT_EQ(t1, signing_timestamp(kUnix2026_ns));
  EXPECT_EQ(signing_timestamp(1420070400LL * 1'000'000'000LL + 10'000), 1u);  // 10 µs after 2015-01-01
  Verifier v(key_from_passphrase("k"));
  Parser p(&v);
  EXPECT_EQ(accepted(p, f1) + accepted(p, f2), 2u);
}

}  // namespace
}  // namespace swiftlet::drivers::mavlink
