// SPDX-License-Identifier: Apache-2.0
// What a new user finds without reading code: the missions, every key of one with its value,
// default, range, unit and doc, and the version.
#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

TEST(Discovery, MissionsListsEveryMission) {
  const RunResult r = run_stdout("missions --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto list = nlohmann::json::parse(r.output);
  std::vector<std::string> names;
  for (const auto& m : list) names.push_back(m["name"]);
  for (const char* m : {"hover", "gap", "pampc_circle", "track", "landing"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), m), names.end()) << m;
  }
}

TEST(Discovery, ParamsListsTheMissionsKeysOnly) {
  const RunResult r = run_stdout("params landing --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = nlohmann::json::parse(r.output);
  bool descent = false, gap = false, hover = false;
  for (const auto& row : rows) {
    const std::string key = row["key"];
    if (key == "landing.descent_speed_mps") {
      descent = true;
      EXPECT_EQ(row["unit"], "m/s");
      EXPECT_TRUE(row.contains("min") && row.contains("max") && row.contains("doc") && row.contains("default"));
    }
    gap = gap || key.rfind("gap.", 0) == 0;
    hover = hover || key.rfind("hover.", 0) == 0;
  }
  EXPECT_TRUE(descent);
  EXPECT_FALSE(gap);    // another mission's keys are not the landing's
  EXPECT_FALSE(hover);
  EXPECT_EQ(run_swiftlet("params nope").exit_code, 2);
}

TEST(Discovery, VersionAndHelpWithDefaults) {
  const RunResult v = run_stdout("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.output.rfind("swiftlet ", 0), 0u) << v.output;
  const RunResult h = run_stdout("replay --help");
  EXPECT_NE(h.output.find("=out/replay"), std::string::npos) << h.output;  // defaults are shown
}

}  // namespace
}  // namespace swiftlet::testing
