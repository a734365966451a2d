// SPDX-License-Identifier: Apache-2.0
// The committed replay fixture (tests/replay/) replays to its recorded outputs, bit for bit.
#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

const std::string kFixture = std::string(SWIFTLET_SOURCE_DIR) + "/tests/replay/hover_takeoff";

TEST(ReplayFixture, ReproducesRecordedOutputsExactly) {
  const auto out = fresh_dir("fixture");
  const RunResult r = run_swiftlet("replay " + kFixture + ".mcap --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output << "\n(if a pipeline changed on purpose: tools/regen-replay-fixture.sh)";
  const auto diff = read_json(out / "replay_diff.json");
  const auto expected = read_json(kFixture + ".expected.json");
  for (const auto& [topic, count] : expected["topics"].items()) {
    ASSERT_TRUE(diff.contains(topic)) << topic;
    EXPECT_EQ(diff[topic]["recorded"], count) << topic;
    EXPECT_EQ(diff[topic]["replayed"], count) << topic;
    EXPECT_TRUE(diff[topic]["identical"].get<bool>()) << topic << ": " << diff[topic].dump();
    EXPECT_EQ(diff[topic]["max_abs_diff"].get<double>(), 0.0) << topic;
  }
}

}  // namespace
}  // namespace swiftlet::testing
