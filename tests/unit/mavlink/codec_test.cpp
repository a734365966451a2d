// SPDX-License-Identifier: Apache-2.0
// The MAVLink 2 codec against the spec: CRC_EXTRA and lengths as common.xml gives them
// (ECOSYSTEM §1.2, checked there against node-mavlink), the reference frames byte for byte,
// truncation and zero-fill both ways, every message through a round trip, and a parser that
// loses no valid frame among random garbage, however the bytes are split.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/mavlink/frame.hpp"
#include "mavlink_test_util.hpp"

namespace swiftlet::drivers::mavlink {
namespace {

using test::from_hex;
using test::serialized;
using test::to_hex;

TEST(MavlinkCodec, CrcExtraAndLengthsAreCommonXmls) {
  struct Expected {
    uint32_t id;
    int crc_extra, min_len, max_len;
  };
  const Expected table[] = {{0, 50, 9, 9},      {11, 89, 6, 6},     {30, 39, 28, 28},   {32, 185, 28, 28},  {76, 152, 33, 33},
                            {77, 143, 3, 10},   {82, 49, 39, 51},   {83, 22, 37, 37},   {105, 93, 62, 63},  {111, 34, 16, 18},
                            {132, 85, 14, 39},  {253, 83, 51, 54},  {331, 91, 230, 233}};
  ASSERT_EQ(kMessages.size(), std::size(table));
  for (const Expected& e : table) {
    const MessageInfo* m = find_message(e.id);
    ASSERT_NE(m, nullptr) << e.id;
    EXPECT_EQ(m->crc_extra, e.crc_extra) << m->name;
    EXPECT_EQ(m->min_length, e.min_len) << m->name;
    EXPECT_EQ(m->max_length, e.max_len) << m->name;
  }
  EXPECT_EQ(find_message(1), nullptr);
}

TEST(MavlinkCodec, HeartbeatIsTheReferenceFrame) {
  Heartbeat hb;
  hb.type = mav::kTypeOnboardController;
  hb.autopilot = mav::kAutopilotInvalid;
  hb.system_status = 4;
  hb.mavlink_version = 3;
  EXPECT_EQ(to_hex(serialized(make_frame(hb, 0, 1, mav::kCompOnboardComputer))), "fd0900000001bf000000000000001208000403aec6");
}

TEST(MavlinkCodec, SignedSetAttitudeTargetIsTheReferenceFrame) {
  SetAttitudeTarget s;
  s.time_boot_ms = 1234;
  s.body_roll_rate = 0.5f;
  s.body_pitch_rate = -0.25f;
  s.body_yaw_rate = 0.1f;
  s.thrust = 0.6f;
  s.target_system = 1;
  s.target_component = 1;
  s.type_mask = mav::kTypeMaskAttitudeIgnore;
  Signer signer(key_from_passphrase("secret"), 3);
  const int64_t t_2025_ns = 1735689600LL * 1'000'000'000LL;
  const auto bytes = serialized(make_frame(s, 7, 255, 190), &signer, t_2025_ns);
  // len 0x27 = 39: the all-zero thrust_body extension is truncated away.
  EXPECT_EQ(to_hex(bytes),
            "fd27010007ffbe520000d20400000000803f0000000000000000000000000000003f000080becdcccc3d9a99193f010180ce880300b007"
            "95b41c0719b21e79db");
}

TEST(MavlinkCodec, TrailingZerosAreTruncatedButNeverTheFirstByte) {
  const Frame zero = make_frame(Heartbeat{.mavlink_version = 0}, 0, 1, 1);
  EXPECT_EQ(zero.len, 1);
  CommandAck ack;
  ack.command = mav::kCmdArmDisarm;  // 400 = 0x0190: bytes 90 01, result 0
  EXPECT_EQ(make_frame(ack, 0, 1, 1).len, 2);
  ack.target_component = 1;  // the last extension byte
  EXPECT_EQ(make_frame(ack, 0, 1, 1).len, 10);
}

TEST(MavlinkCodec, AcceptsLengthZeroAndLongerThanKnownPayloads) {
  // node-mavlink emits len 0 for an all-zero payload (ECOSYSTEM §1.2).
  Parser parser;
  Frame f;
  const auto bytes = from_hex("fd00000000fe01000000537c");
  parser.push(bytes);
  ASSERT_TRUE(parser.next(f));
  Heartbeat hb{.mavlink_version = 7};
  ASSERT_TRUE(decode(f, hb));
  EXPECT_EQ(hb.mavlink_version, 0);  // zero-filled
  EXPECT_EQ(f.sysid, 254);

  // A newer definition's longer payload: our fields read, the rest ignored.
  Heartbeat sent{.custom_mode = 0x00060000, .type = 2, .autopilot = 12, .base_mode = 129, .system_status = 4};
  Frame longer = make_frame(sent, 9, 1, 1);
  longer.len = 20;
  longer.payload[15] = 0xAB;
  const auto wire = serialized(longer);
  Parser p2;
  p2.push(wire);
  ASSERT_TRUE(p2.next(f));
  EXPECT_EQ(f.len, 20);
  Heartbeat got;
  ASSERT_TRUE(decode(f, got));
  EXPECT_TRUE(test::same_payload(got, sent));
}

TEST(MavlinkCodec, EveryMessageRoundTrips) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 50; ++i) {
    test::for_each_message([&](auto proto) {
      using M = decltype(proto);
      const M m = test::random_message<M>(rng);
      Parser p;
      p.push(serialized(make_frame(m, static_cast<uint8_t>(i), 42, 191)));
      Frame f;
      ASSERT_TRUE(p.next(f)) << M::kName;
      M back{};
      ASSERT_TRUE(decode(f, back));
      EXPECT_TRUE(test::same_payload(m, back)) << M::kName;
      if constexpr (!std::is_same_v<M, SetMode>) {
        SetMode other;
        EXPECT_FALSE(decode(f, other));  // not the message it holds
      }
    });
  }
}

// Random valid frames separated by garbage that is rich in STX bytes and in headers that look
// valid (known message id, plausible length), fed in random splits: every frame comes out, in
// order, and nothing else does.
TEST(MavlinkParser, LosesNoValidFrameAmongGarbage) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<uint8_t> stream;
    std::vector<std::vector<uint8_t>> sent;
    for (int i = 0; i < 150; ++i) {
      const int kind = static_cast<int>(rng() % 3);
      Frame f;
      if (kind == 0) f = make_frame(test::random_message<HighresImu>(rng), static_cast<uint8_t>(i), 1, 1);
      if (kind == 1) f = make_frame(test::random_message<Heartbeat>(rng), static_cast<uint8_t>(i), 1, 1);
      if (kind == 2) f = make_frame(test::random_message<Odometry>(rng), static_cast<uint8_t>(i), 1, 1);
      const auto bytes = serialized(f);
      sent.push_back(bytes);
      stream.insert(stream.end(), bytes.begin(), bytes.end());
      const size_t garbage = rng() % 40;
      for (size_t g = 0; g < garbage; ++g) {
        const uint64_t r = rng() % 10;
        if (r < 3) {
          stream.push_back(kStx);
        } else if (r == 3) {  // a false header: STX, a length, no flags, a known id
          const uint8_t fake[] = {kStx, static_cast<uint8_t>(rng() % 64), 0, 0, 0, 1, 1, 105, 0, 0};
          stream.insert(stream.end(), std::begin(fake), std::end(fake));
        } else {
          stream.push_back(static_cast<uint8_t>(rng()));
        }
      }
    }
    Parser parser;
    std::vector<std::vector<uint8_t>> got;
    size_t at = 0;
    while (at < stream.size()) {
      const size_t n = std::min<size_t>(1 + rng() % 64, stream.size() - at);
      parser.feed(std::span<const uint8_t>(stream.data() + at, n), [&](const Frame& f) { got.push_back(serialized(f)); },
                  at + n == stream.size());
      at += n;
    }
    // A false candidate may be followed by a real frame that happens to checksum as its tail only
    // with probability ~2^-16 per candidate; none does with these seeds, and every frame is there.
    ASSERT_EQ(got.size(), sent.size()) << "seed " << seed;
    for (size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(got[i], sent[i]) << "seed " << seed << " frame " << i;
    EXPECT_GT(parser.stats().bad_crc + parser.stats().bytes_skipped, 0u);
  }
}

TEST(MavlinkParser, DropsACorruptFrameAndCountsIt) {
  std::mt19937_64 rng(3);
  auto a = serialized(make_frame(test::random_message<Attitude>(rng), 1, 1, 1));
  const auto b = serialized(make_frame(test::random_message<Attitude>(rng), 2, 1, 1));
  a[15] ^= 0x40;
  Parser p;
  std::vector<uint8_t> both(a);
  both.insert(both.end(), b.begin(), b.end());
  std::vector<uint8_t> seqs;
  p.feed(both, [&](const Frame& f) { seqs.push_back(f.seq); }, true);
  EXPECT_EQ(seqs, std::vector<uint8_t>{2});
  EXPECT_EQ(p.stats().bad_crc, 1u);
}

TEST(MavlinkParser, DropsUnknownIncompatFlagsAndUnknownMessages) {
  std::mt19937_64 rng(4);
  auto flagged = serialized(make_frame(test::random_message<Attitude>(rng), 1, 1, 1));
  flagged[2] = 0x02;  // an incompat flag we do not implement: must not be parsed
  std::vector<uint8_t> unknown = from_hex("fd0100000001010100000000");  // msgid 1 (SYS_STATUS): not ours
  const auto good = serialized(make_frame(test::random_message<Attitude>(rng), 3, 1, 1));
  std::vector<uint8_t> all(flagged);
  all.insert(all.end(), unknown.begin(), unknown.end());
  all.insert(all.end(), good.begin(), good.end());
  Parser p;
  std::vector<uint8_t> seqs;
  p.feed(all, [&](const Frame& f) { seqs.push_back(f.seq); }, true);
  EXPECT_EQ(seqs, std::vector<uint8_t>{3});
  EXPECT_EQ(p.stats().unknown_incompat, 1u);
  EXPECT_EQ(p.stats().unknown_msgid, 1u);
}

TEST(MavlinkParser, ATruncatedTailIsGivenUpOnlyAtTheEnd) {
  std::mt19937_64 rng(5);
  const auto f = serialized(make_frame(test::random_message<HighresImu>(rng), 9, 1, 1));
  Parser p;
  Frame out;
  p.push(std::span<const uint8_t>(f.data(), f.size() - 3));
  EXPECT_FALSE(p.next(out));  // waits for the rest
  p.push(std::span<const uint8_t>(f.data() + f.size() - 3, 3));
  ASSERT_TRUE(p.next(out));
  EXPECT_EQ(out.seq, 9);
  p.push(std::span<const uint8_t>(f.data(), 20));
  EXPECT_FALSE(p.next(out, true));  // the end: given up, nothing left behind
  p.push(f);
  EXPECT_TRUE(p.next(out, true));
}

}  // namespace
}  // namespace swiftlet::drivers::mavlink
