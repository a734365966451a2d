// SPDX-License-Identifier: Apache-2.0
// `swiftlet morph tradeoffs` (Sec. E.4.2, Fig. E.5) through the binary: the four morphologies of
// the foldable vehicle with X as the reference, JSON and the radar chart; bad input is one line and
// exit 2.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

TEST(MorphCommand, TradeoffsGiveFourMorphologiesNormalizedToX) {
  const RunResult r = run_stdout("morph tradeoffs --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["vehicle"], "foldable_580g");
  ASSERT_EQ(j["morphologies"].size(), 4u);
  const auto& x = j["morphologies"][0];
  EXPECT_EQ(x["name"], "X");
  for (const char* k : {"alpha_x", "alpha_y", "size_x", "size_y", "endurance"}) {
    EXPECT_DOUBLE_EQ(x["normalized"][k].get<double>(), 1.0) << k;
  }
  for (const auto& m : j["morphologies"]) {
    EXPECT_TRUE(m["hover_feasible"].get<bool>()) << m["name"];
    EXPECT_GT(m["alpha_max_x_radps2"].get<double>(), 0.0) << m["name"];
  }
  EXPECT_EQ(j["morphologies"][1]["name"], "T");
  EXPECT_LT(j["morphologies"][1]["normalized"]["endurance"].get<double>(), 1.0);
  EXPECT_GT(j["morphologies"][3]["normalized"]["size_x"].get<double>(), 1.2);  // O: smaller
}

TEST(MorphCommand, DrawsTheRadarChart) {
  const auto dir = fresh_dir("morph_plot");
  const RunResult r = run_swiftlet("morph tradeoffs --plot " + (dir / "fig_e5.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir / "fig_e5.png"), 10000u);
  EXPECT_TRUE(std::filesystem::exists(dir / "fig_e5.json"));
}

TEST(MorphCommand, BadInputIsOneLineAndExit2) {
  for (const std::string& args : {std::string("morph tradeoffs --vehicle /nonexistent.yaml"),
                                  std::string("morph tradeoffs --vehicle no_such_vehicle"),
                                  std::string("morph tradeoffs --plot out.jpg"), std::string("morph wobble")}) {
    const RunResult r = run_swiftlet(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace swiftlet::testing
