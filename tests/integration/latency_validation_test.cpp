// SPDX-License-Identifier: Apache-2.0
// App. C's closed-loop validation in lockstep (issue 10; the sweep is `make campaign-latency`):
// the dodging quadrotor flies straight at a static pillar (config/validation/dodge_pillar.yaml), a
// range oracle reports it within s = 4 m, 0.2 s later the avoidance side-steps with the bang-bang
// of (C.6) at ū = 10 m/s² over r = 0.5 m; the model's v̄ = s / (τ + 2√(r/ū)) (C.9) is 6.18 m/s.
// At 0.85 v̄ it avoids, at 1.15 v̄ it hits; with the avoidance off it hits at 0.85 v̄ too, and
// without the added latency it avoids at 1.15 v̄ — so the latency is what decides.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

const std::string kConfig = std::string(SWIFTLET_SOURCE_DIR) + "/config/validation/dodge_pillar.yaml";
constexpr double kVbar = 4.0 / (0.2 + 2.0 * 0.22360679774997896);  // (C.9): s = 4, τ = 0.2, r = 0.5, ū = 10

nlohmann::json fly(const std::string& name, double speed_mps, const std::string& sets, int expected_exit) {
  const auto dir = fresh_dir(name);
  const RunResult r = run_swiftlet("sim dodge --config " + kConfig + " --seed 1 --out " +
                                   dir.string() + " --set dodge.speed_mps=" + std::to_string(speed_mps) + " " + sets);
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  return read_summary(dir);
}

TEST(LatencyValidation, BelowTheModelsSafeSpeedItAvoidsThePillarAboveItHits) {
  const auto below = fly("latency_below", 0.85 * kVbar, "", 0);
  const auto& m = below["metrics"];
  EXPECT_FALSE(m["pillar_hit"].get<bool>());
  EXPECT_TRUE(m["pillar_seen"].get<bool>());
  EXPECT_GT(m["pillar_min_gap_m"].get<double>(), 0.0);
  EXPECT_NEAR(m["speed_at_range_mps"].get<double>(), 0.85 * kVbar, 0.1);
  // τ as flown: the added 0.2 s plus the graph's own (nothing in lockstep: the oracle's detection
  // and the avoidance's command fall in one tick), and the model's v̄ for it.
  EXPECT_NEAR(m["reaction_s"].get<double>(), 0.2, 0.002);
  EXPECT_NEAR(m["model_v_bar_mps"].get<double>(), kVbar, 0.02);
  EXPECT_EQ(m["early_reactions"], 0);
  EXPECT_EQ(below["avoidance"]["evasions"], 1);
  EXPECT_EQ(below["avoidance"]["delay_dropped"], 0);
  EXPECT_GT(below["pillar_oracle"]["detections"].get<int>(), 100);

  const auto above = fly("latency_above", 1.15 * kVbar, "", 1);
  EXPECT_TRUE(above["metrics"]["pillar_hit"].get<bool>());
  EXPECT_EQ(above["failure_reason"], "the vehicle hit the pillar");

  // Baselines: nothing avoids at 0.85 v̄ without the avoidance; without the added latency the
  // same avoidance clears the pillar at 1.15 v̄.
  const auto off = fly("latency_off", 0.85 * kVbar, "--set dodge.enabled=false", 1);
  EXPECT_TRUE(off["metrics"]["pillar_hit"].get<bool>());
  const auto prompt = fly("latency_prompt", 1.15 * kVbar, "--set perception.added_latency_s=0", 0);
  EXPECT_FALSE(prompt["metrics"]["pillar_hit"].get<bool>());
  EXPECT_LT(prompt["metrics"]["reaction_s"].get<double>(), 0.002);
}

// A pillar needs the external detector and the external detector a pillar: one clear error, exit 2.
TEST(LatencyValidation, APillarWithoutTheExternalDetectorIsRejected) {
  const auto dir = fresh_dir("latency_bad");
  const RunResult r = run_swiftlet("sim dodge --config " + kConfig + " --out " +
                                   dir.string() + " --set dodge.detector=events");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("pillar.enabled and dodge.detector=external go together"), std::string::npos) << r.output;
  const RunResult late = run_swiftlet("sim dodge --config " + kConfig + " --out " +
                                      dir.string() + " --set perception.added_latency_s=0.45 --set avoidance.tracker.max_age_s=0.4");
  EXPECT_EQ(late.exit_code, 2) << late.output;
  EXPECT_NE(late.output.find("must be below avoidance.tracker.max_age_s"), std::string::npos) << late.output;
}

}  // namespace
}  // namespace swiftlet::testing
