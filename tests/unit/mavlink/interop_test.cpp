// SPDX-License-Identifier: Apache-2.0
// Our MAVLink 2 codec against an independent one, node-mavlink (tools/mavlink-peer, pinned):
// every message we speak, with random values, signed and unsigned, both ways — node-mavlink
// checks our CRCs and signatures and reads our fields; we check its frames, reject its signed
// frames under the wrong key or replayed, and its unsigned ones when signing is required; and on
// node-mavlink's own recorded capture both parsers find the same frames of every message we know.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/mavlink/frame.hpp"
#include "mavlink_test_util.hpp"

namespace swiftlet::drivers::mavlink {
namespace {

const std::string kPeerDir = std::string(SWIFTLET_SOURCE_DIR) + "/tools/mavlink-peer";
constexpr int64_t kUnix2026_ns = 1'767'225'600LL * 1'000'000'000LL;

// Runs the peer with `input` on stdin; its stdout, line by line.
std::vector<std::string> run_peer(const std::string& args, const std::string& input) {
  const auto in = std::filesystem::temp_directory_path() / ("mavlink_peer_in_" + std::to_string(::getpid()));
  std::ofstream(in) << input;
  const std::string cmd = "node " + kPeerDir + "/peer.mjs " + args + " < " + in.string() + " 2>&1";
  std::vector<std::string> lines;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    std::string cur;
    for (int c; (c = std::fgetc(p)) != EOF;) {
      if (c == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur += static_cast<char>(c);
      }
    }
    EXPECT_EQ(::pclose(p), 0) << cmd << "\n" << (lines.empty() ? "" : lines.back());
  }
  std::filesystem::remove(in);
  return lines;
}

bool peer_installed() { return std::filesystem::exists(kPeerDir + "/node_modules/node-mavlink/package.json"); }

struct Sent {
  uint32_t msgid;
  uint8_t seq;
  nlohmann::json fields;
  bool is_signed;
};

TEST(MavlinkInterop, NodeMavlinkReadsOurFramesAndChecksOurSignatures) {
  ASSERT_TRUE(peer_installed()) << "run tools/install-deps.sh (npm ci in tools/mavlink-peer)";
  std::mt19937_64 rng(11);
  Signer signer(key_from_passphrase("swiftlet"), 2);
  std::string hex;
  std::vector<Sent> sent;
  int64_t t = kUnix2026_ns;
  for (int round = 0; round < 8; ++round) {
    test::for_each_message([&](auto proto) {
      using M = decltype(proto);
      const M m = test::random_message<M>(rng);
      const uint8_t seq = static_cast<uint8_t>(sent.size());
      const bool sign = round % 2 == 1;
      hex += test::to_hex(test::serialized(make_frame(m, seq, 1, mav::kCompOnboardComputer), sign ? &signer : nullptr, t += 1'000'000)) + "\n";
      sent.push_back({M::kId, seq, test::fields_json(m), sign});
    });
  }
  const auto lines = run_peer("decode swiftlet", hex);
  ASSERT_EQ(lines.size(), sent.size() + 1);
  for (size_t i = 0; i < sent.size(); ++i) {
    const auto got = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(got["msgid"], sent[i].msgid);
    EXPECT_EQ(got["seq"], sent[i].seq);
    EXPECT_EQ(got["signed"], sent[i].is_signed);
    if (sent[i].is_signed) {
      EXPECT_TRUE(got["signature_ok"].get<bool>()) << lines[i];
      EXPECT_EQ(got["link_id"], 2);
    }
    // node-mavlink's values, read back into our message, give our payload byte for byte.
    test::for_each_message([&](auto proto) {
      using M = decltype(proto);
      if (M::kId != sent[i].msgid) return;
      EXPECT_TRUE(test::same_payload(test::from_fields_json<M>(got["fields"]), test::from_fields_json<M>(sent[i].fields)))
          << M::kName << "\nours " << sent[i].fields.dump() << "\nnode " << got["fields"].dump();
    });
  }
  const auto stats = nlohmann::json::parse(lines.back())["stats"];
  EXPECT_EQ(stats["valid"], sent.size());
  EXPECT_EQ(stats["invalid"], 0);
}

TEST(MavlinkInterop, WeReadNodeMavlinksFramesAndEnforceItsSignatures) {
  ASSERT_TRUE(peer_installed()) << "run tools/install-deps.sh (npm ci in tools/mavlink-peer)";
  std::mt19937_64 rng(12);
  std::string specs;
  std::vector<Sent> sent;
  int64_t t_ms = kUnix2026_ns / 1'000'000;
  for (int round = 0; round < 8; ++round) {
    test::for_each_message([&](auto proto) {
      using M = decltype(proto);
      const M m = test::random_message<M>(rng);
      const uint8_t seq = static_cast<uint8_t>(sent.size());
      const bool sign = round % 2 == 1;
      nlohmann::json spec{{"msgid", M::kId}, {"seq", seq}, {"sysid", 1}, {"compid", 1}, {"fields", test::fields_json(m)}};
      if (sign) spec["sign"] = {{"passphrase", "swiftlet"}, {"link_id", 4}, {"unix_ms", t_ms += 5}};
      specs += spec.dump() + "\n";
      sent.push_back({M::kId, seq, spec["fields"], sign});
    });
  }
  const auto lines = run_peer("encode", specs);
  ASSERT_EQ(lines.size(), sent.size());
  std::string unsigned_bytes, signed_bytes;
  for (size_t i = 0; i < sent.size(); ++i) (sent[i].is_signed ? signed_bytes : unsigned_bytes) += lines[i];
  const auto unsigned_frames = test::from_hex(unsigned_bytes), signed_frames = test::from_hex(signed_bytes);

  // Without signing required: every frame (unsigned first, then signed: the order the bytes are
  // concatenated in), each field as node-mavlink wrote it.
  std::vector<const Sent*> order;
  for (const Sent& s : sent) {
    if (!s.is_signed) order.push_back(&s);
  }
  for (const Sent& s : sent) {
    if (s.is_signed) order.push_back(&s);
  }
  Parser check;
  size_t k = 0;
  check.feed(test::from_hex(unsigned_bytes + signed_bytes), [&](const Frame& f) {
    ASSERT_LT(k, order.size());
    const Sent& s = *order[k++];
    EXPECT_EQ(f.msgid, s.msgid);
    EXPECT_EQ(f.seq, s.seq);
    EXPECT_EQ(f.is_signed(), s.is_signed);
    test::for_each_message([&](auto proto) {
      using M = decltype(proto);
      if (M::kId != f.msgid) return;
      M got{};
      ASSERT_TRUE(decode(f, got));
      EXPECT_TRUE(test::same_payload(got, test::from_fields_json<M>(s.fields))) << M::kName;
    });
  }, true);
  EXPECT_EQ(k, sent.size());
  EXPECT_EQ(check.stats().bad_crc, 0u);

  // Signing required: its signed frames pass once, the replay and its unsigned ones do not.
  Verifier verifier(key_from_passphrase("swiftlet"));
  Parser strict(&verifier);
  size_t accepted = 0;
  strict.feed(signed_frames, [&](const Frame& f) { accepted += f.link_id == 4 ? 1 : 0; }, true);
  EXPECT_EQ(accepted, sent.size() / 2);
  strict.feed(signed_frames, [&](const Frame&) { ++accepted; }, true);
  strict.feed(unsigned_frames, [&](const Frame&) { ++accepted; }, true);
  EXPECT_EQ(accepted, sent.size() / 2);
  EXPECT_EQ(strict.stats().replayed, sent.size() / 2);
  EXPECT_EQ(strict.stats().unsigned_rejected, sent.size() / 2);
  Verifier wrong(key_from_passphrase("not it"));
  Parser other(&wrong);
  other.feed(signed_frames, [&](const Frame&) { ADD_FAILURE() << "accepted under the wrong key"; }, true);
  EXPECT_EQ(other.stats().bad_signature, sent.size() / 2);
}

// node-mavlink's recorded capture (its examples/, 3412 MAVLink 2 packets from a vehicle): per
// message id we know, both parsers find the same number of frames.
TEST(MavlinkInterop, BothParsersAgreeOnARecordedCapture) {
  ASSERT_TRUE(peer_installed()) << "run tools/install-deps.sh (npm ci in tools/mavlink-peer)";
  const std::string path = kPeerDir + "/node_modules/node-mavlink/examples/mavlink-v2-3412-packets.bin";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::vector<uint8_t> bytes;
  for (char c; in.get(c);) bytes.push_back(static_cast<uint8_t>(c));
  std::map<uint32_t, int> ours, theirs;
  Parser p;
  p.feed(bytes, [&](const Frame& f) { ++ours[f.msgid]; }, true);
  const auto lines = run_peer("decode", test::to_hex(bytes));
  ASSERT_FALSE(lines.empty());
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    const auto j = nlohmann::json::parse(lines[i]);
    if (find_message(j["msgid"].get<uint32_t>()) != nullptr) ++theirs[j["msgid"].get<uint32_t>()];
  }
  EXPECT_FALSE(ours.empty());
  EXPECT_EQ(ours, theirs);
  int total = 0;
  for (const auto& [id, n] : ours) total += n;
  RecordProperty("frames_of_known_messages", total);
}

}  // namespace
}  // namespace swiftlet::drivers::mavlink
