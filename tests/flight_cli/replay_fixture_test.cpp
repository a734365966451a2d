// SPDX-License-Identifier: Apache-2.0
// The committed replay fixtures (tests/replay/) replay to their recorded outputs, bit for bit:
// a hover take-off (IMU and pose), and a landing with the pad in view (also down-camera frames,
// range samples and the tag detections made from them).
#include <gtest/gtest.h>

#include <map>

#include "../support/run_swiftlet.hpp"
#include "core/mcap/mcap_reader.hpp"
#include "core/mcap/mcap_writer.hpp"

namespace swiftlet::testing {
namespace {

class ReplayFixture : public ::testing::TestWithParam<const char*> {};

TEST_P(ReplayFixture, ReproducesRecordedOutputsExactly) {
  const std::string fixture = std::string(SWIFTLET_SOURCE_DIR) + "/tests/replay/" + GetParam();
  const auto out = fresh_dir(std::string("fixture_") + GetParam());
  const RunResult r = run_swiftlet("replay " + fixture + ".mcap --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output << "\n(if a pipeline changed on purpose: tools/regen-replay-fixture.sh)";
  const auto diff = read_json(out / "replay_diff.json");
  const auto expected = read_json(fixture + ".expected.json");
  ASSERT_EQ(diff.size(), expected["topics"].size()) << diff.dump();
  for (const auto& [topic, count] : expected["topics"].items()) {
    ASSERT_TRUE(diff.contains(topic)) << topic;
    EXPECT_EQ(diff[topic]["recorded"], count) << topic;
    EXPECT_EQ(diff[topic]["replayed"], count) << topic;
    EXPECT_TRUE(diff[topic]["identical"].get<bool>()) << topic << ": " << diff[topic].dump();
    EXPECT_EQ(diff[topic]["max_abs_diff"].get<double>(), 0.0) << topic;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, ReplayFixture, ::testing::Values("hover_takeoff", "landing_pad_in_view"));

// Copies `from` without the messages on `drop` (channel and schema records stay).
void copy_without(const std::string& from, const std::string& to, const std::string& drop) {
  mcap::LogContents log;
  mcap::ReadError error;
  ASSERT_TRUE(mcap::read_log(from, log, error)) << error.what;
  mcap::Writer w;
  std::string err;
  ASSERT_TRUE(w.open(to, {}, err)) << err;
  std::map<uint16_t, uint16_t> schema_ids, channel_ids;
  for (const auto& s : log.schemas) schema_ids[s.id] = w.add_schema(s.name, s.encoding, s.data);
  for (const auto& c : log.channels) {
    channel_ids[c.id] = w.add_channel(schema_ids[c.schema_id], c.topic, c.message_encoding, c.metadata);
  }
  uint16_t dropped = 0xFFFF;
  for (const auto& c : log.channels) {
    if (c.topic == drop) dropped = c.id;
  }
  for (mcap::Message m : log.messages) {
    if (m.channel_id == dropped) continue;
    m.channel_id = channel_ids[m.channel_id];
    ASSERT_TRUE(w.write(m));
  }
  ASSERT_TRUE(w.close(err)) << err;
}

// What crossed the driver boundary is what replays: a landing log without its frames or its
// range samples cannot drive the landing flight graph, and says which topic is missing.
TEST(ReplayFixture, LandingLogWithoutFramesOrRangeIsRefused) {
  const std::string fixture = std::string(SWIFTLET_SOURCE_DIR) + "/tests/replay/landing_pad_in_view.mcap";
  for (const char* topic : {"/camera", "/range"}) {
    const auto dir = fresh_dir(std::string("fixture_without") + (topic + 1));
    const std::string log = (dir / "log.mcap").string();
    copy_without(fixture, log, topic);
    const RunResult r = run_swiftlet("replay " + log + " --out " + (dir / "replay").string(), true);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(std::string("the log has no ") + topic), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace swiftlet::testing
