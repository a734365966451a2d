// SPDX-License-Identifier: Apache-2.0
// Lockstep `tour` missions through the real binary (issue 09): one state machine takes off, folds
// through a window narrower than the vehicle, unfolds, explores for the moving platform with the
// down camera (rendered, libapriltag in the loop), tracks it and lands on it. Baseline: forced to
// stay in X, the same flight hits the frame and never gets to the platform.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

TEST(TourMission, FoldsThroughTheGapThenFindsTracksAndLandsOnThePlatform) {
  const auto dir = fresh_dir("tour");
  const RunResult r = run_swiftlet("sim tour --seed 2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_summary(dir);
  const auto m = s["metrics"];
  EXPECT_EQ(m["morphology_chosen"], "H");
  EXPECT_TRUE(m["passed"].get<bool>());
  EXPECT_FALSE(m["collided"].get<bool>());
  EXPECT_TRUE(m["landed"].get<bool>());
  EXPECT_LT(m["touchdown_err_m"].get<double>(), 0.25);
  EXPECT_GT(m["pad_detections"].get<int>(), 10);
  EXPECT_GT(m["morph_steps"].get<int>(), 0);
  // Every mode of both legs, in the order of the one state machine.
  const std::vector<std::string> expected{"Idle",  "Takeoff", "GapApproach", "Fold", "GapTraverse", "Hover", "Unfold",
                                          "Hover", "Takeoff", "Explore",     "Track"};
  const auto modes = m["modes"].get<std::vector<std::string>>();
  ASSERT_GE(modes.size(), expected.size() + 2);
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(modes[i], expected[i]) << i;
  EXPECT_EQ(modes[modes.size() - 2], "Land");
  EXPECT_EQ(modes.back(), "Landed");
  EXPECT_EQ(s["tasks"]["rate_loop"]["overruns"].get<int>(), 0);

  // The same seed flies the same tour, to the bit.
  const auto again = fresh_dir("tour_again");
  ASSERT_EQ(run_swiftlet("sim tour --seed 2 --out " + again.string()).exit_code, 0);
  EXPECT_EQ(read_summary(again)["metrics"].dump(), m.dump());
}

TEST(TourMission, ForcedToStayInXItHitsTheGapFrame) {
  const auto dir = fresh_dir("tour_x");
  const RunResult r = run_swiftlet("sim tour --seed 2 --set tour.fold_gap.force_morphology=X --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto s = read_summary(dir);
  EXPECT_TRUE(s["metrics"]["collided"].get<bool>());
  EXPECT_FALSE(s["metrics"]["landed"].get<bool>());
  EXPECT_EQ(s["failure_reason"], "collided with the gap frame");
}

}  // namespace
}  // namespace swiftlet::testing
