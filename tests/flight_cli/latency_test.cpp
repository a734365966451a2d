// SPDX-License-Identifier: Apache-2.0
// `swiftlet latency` as users run it: the Table C.1 JSON rows with exactly the pinned entries
// matching (and the notes' alternative ranges matching), the text table's tally; speed, tolerance
// and sensitivity against the closed forms, from given values and from each sensor's camera; bad
// input (negative, non-finite, missing, unknown sensor or figure, an option the sensor does not
// use) is one line on stderr and exit 2; the four figures are PNGs with their curves beside them.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(LatencyTable, JsonRowsPinWhichEntriesMatch) {
  const RunResult r = run_stdout("latency table --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = json_lines(r.output);
  ASSERT_EQ(rows.size(), 30u);
  const std::set<std::pair<int, double>> expected_mismatches = {
      {2, 200.0},                                                         // mono 2 m, 0.033 s
      {4, 10.0}, {4, 25.0}, {4, 50.0}, {5, 10.0}, {5, 25.0}, {5, 50.0},   // mono 4 m rows
      {6, 10.0}, {6, 25.0}, {6, 50.0}, {7, 10.0}, {7, 25.0}, {7, 50.0},   // mono 6 m rows
      {8, 10.0}, {8, 25.0}, {8, 50.0}, {9, 10.0}, {9, 25.0}, {9, 50.0},
      {14, 10.0},                                                         // stereo 5 m, 0.043 s
  };
  std::set<std::pair<int, double>> mismatches;
  int entries = 0, event_rows = 0;
  for (const auto& row : rows) {
    const int n = row["row"];
    const std::string sensor = row["sensor"];
    ASSERT_EQ(row["entries"].size(), sensor == "mono_event" ? 1u : 4u) << n;
    for (const auto& e : row["entries"]) {
      ++entries;
      EXPECT_NEAR(e["delta_mps"].get<double>(), e["computed_mps"].get<double>() - e["published_mps"].get<double>(),
                  1e-12);
      if (e["match"].get<bool>()) {
        EXPECT_LE(std::abs(e["delta_mps"].get<double>()), 0.01 + 1e-9) << n;
        EXPECT_FALSE(e.contains("note")) << n;
        continue;
      }
      mismatches.insert({n, e["accel_mps2"].get<double>()});
      EXPECT_TRUE(e.contains("note")) << n;
      // The 4 m and 6 m mono rows' first columns are (C.9) at 3 m and 4 m.
      if (sensor == "mono_frame" && n >= 4) {
        EXPECT_EQ(e["alt_range_m"].get<double>(), row["range_m"].get<double>() == 4.0 ? 3.0 : 4.0);
        EXPECT_TRUE(e["alt_match"].get<bool>()) << n;
      } else {
        EXPECT_FALSE(e.contains("alt_range_m")) << n;
      }
    }
    if (sensor == "mono_event") {
      ++event_rows;
      EXPECT_EQ(row["focal_px"].get<double>(), 305.0);
      EXPECT_TRUE(row["latency_match"].get<bool>()) << n;  // τ_E agrees with the printed 1 ms digit
    }
  }
  EXPECT_EQ(entries, 84);
  EXPECT_EQ(event_rows, 12);
  EXPECT_EQ(mismatches, expected_mismatches);
  // Spot values: the model's, not the printed ones.
  EXPECT_NEAR(rows[0]["entries"][0]["computed_mps"].get<double>(), 2.0 / (0.026 + 2.0 * std::sqrt(0.075)), 1e-12);
  EXPECT_NEAR(rows[9]["model_latency_s"].get<double>(), 1.0 / 60.0, 1e-15);  // stereo's 0.017
}

TEST(LatencyTable, TextTallies) {
  const RunResult r = run_stdout("latency table");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("64 of 84 printed speeds reproduced within 0.01 m/s"));
  EXPECT_THAT(r.output, HasSubstr("mono frame 17/36, stereo frame 35/36, mono event 12/12"));
  EXPECT_THAT(r.output, HasSubstr("of the other 20, 18 reproduce at the range their note gives"));
  EXPECT_THAT(r.output, HasSubstr("f = 305 px"));
  EXPECT_THAT(r.output, HasSubstr("12.83 |  12.864*"));
}

TEST(LatencyModelCli, SpeedFromGivenValuesAndFromEachSensor) {
  // Sec. C.7's point: v̄ = 10 m/s.
  RunResult r = run_stdout("latency speed --range 2.5 --latency 0.05 --accel 50 --radius 0.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["cases"][0]["speed_mps"].get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(j["avoidance_time_s"].get<double>(), 0.2, 1e-15);

  // Mono: the two bounds of Sec. C.9.2 for C.4.2's camera.
  r = run_stdout("latency speed --sensor mono --range 4 --frame-rate 50 --exposure 0.005 --transfer-time 0.0004 "
                 "--accel 25 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_NEAR(j["cases"][0]["latency_s"].get<double>(), 0.0254, 1e-12);
  EXPECT_NEAR(j["cases"][1]["latency_s"].get<double>(), 0.040, 1e-12);
  EXPECT_NEAR(j["cases"][1]["speed_mps"].get<double>(), 4.0 / (0.04 + 2.0 * std::sqrt(0.03)), 1e-12);

  // Stereo from the rig (C.11: 0.2 × 400 px × 0.1 m = 8 m) and 60 Hz / datasheet: Table C.1's
  // 57.50 and 41.56 at 200 m/s².
  r = run_stdout("latency speed --sensor stereo --focal-px 400 --baseline 0.1 --depth-error 0.2 --frame-rate 60 "
                 "--datasheet-latency 0.07 --accel 200 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["range_m"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(j["cases"][0]["speed_mps"].get<double>(), 57.50, 0.005);
  EXPECT_NEAR(j["cases"][1]["speed_mps"].get<double>(), 41.56, 0.005);

  // Event: (C.9) with (C.14), Table C.1's 13.98 at 5 m and 25 m/s²; the latency is (C.14) there.
  r = run_stdout("latency speed --sensor event --range 5 --focal-px 305 --accel 25 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  const double v = j["cases"][0]["speed_mps"];
  const double dd = 25.0 / (305.0 * 0.5 + 5.0);
  EXPECT_NEAR(v, (5.0 - dd) / (2.0 * std::sqrt(0.03)), 1e-9);
  EXPECT_NEAR(v, 13.98, 0.005);
  EXPECT_NEAR(j["cases"][0]["latency_s"].get<double>(), dd / v, 1e-12);
  EXPECT_NEAR(j["event_camera"]["approach_m"].get<double>(), dd, 1e-12);
}

TEST(LatencyModelCli, ToleranceAndSensitivity) {
  RunResult r = run_stdout("latency tolerance --range 4 --speed 10 --accel 25 --latency 0.03 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  const double tau_max = 0.4 - 2.0 * std::sqrt(0.03);
  EXPECT_NEAR(j["max_latency_s"].get<double>(), tau_max, 1e-12);
  EXPECT_TRUE(j["avoidable"].get<bool>());
  EXPECT_NEAR(j["cases"][0]["margin_s"].get<double>(), tau_max - 0.03, 1e-12);
  EXPECT_TRUE(j["cases"][0]["safe"].get<bool>());
  // Too fast for any sensor: a negative tolerance and a negative margin.
  r = run_stdout("latency tolerance --range 2 --speed 10 --accel 10 --latency 0.01 --json");
  j = nlohmann::json::parse(r.output);
  EXPECT_LT(j["max_latency_s"].get<double>(), 0.0);
  EXPECT_FALSE(j["avoidable"].get<bool>());
  EXPECT_FALSE(j["cases"][0]["safe"].get<bool>());

  r = run_stdout("latency sensitivity --range 2.5 --latency 0.05 --accel 50 --radius 0.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output)["cases"][0];
  EXPECT_NEAR(j["d_speed_d_range_per_s"].get<double>(), 4.0, 1e-12);     // 1 / D, D = 0.25 s
  EXPECT_NEAR(j["d_speed_d_latency_mps2"].get<double>(), -40.0, 1e-12);  // −s / D²
  EXPECT_NEAR(j["d_speed_d_accel_s"].get<double>(), 2.5 * std::sqrt(0.5) * std::pow(50.0, -1.5) / 0.0625, 1e-12);
  EXPECT_NEAR(j["elasticity"]["latency"].get<double>(), -0.2, 1e-12);
  EXPECT_NEAR(j["elasticity"]["accel"].get<double>(), 0.4, 1e-12);
}

TEST(LatencyModelCli, BadInputIsOneLineAndExit2) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"speed --range -2 --latency 0.01 --accel 10", "--range: expected a positive number"},
      {"speed --range 2 --latency -0.01 --accel 10", "--latency: expected a non-negative number"},
      {"speed --range nan --latency 0.01 --accel 10", "--range: expected a finite number"},
      {"speed --range 2 --latency 0.01 --accel inf", "--accel: expected a finite number"},
      {"speed --range 2 --latency 0.01", "missing --accel"},
      {"speed --range 2 --accel 10", "missing --latency"},
      {"speed --latency 0.01 --accel 10", "missing --range"},
      {"tolerance --range 2 --accel 10", "missing --speed"},
      {"speed --sensor lidar --range 2 --latency 0.01 --accel 10", "unknown sensor 'lidar'"},
      {"speed --range 2 --latency 0.01 --accel 10 --baseline 0.1", "--baseline: a camera option needs --sensor"},
      {"speed --sensor mono --range 2 --latency 0.01 --accel 10 --frame-rate 50", "--frame-rate: not used"},
      {"speed --sensor event --range 2 --accel 10", "missing --focal-px"},
      {"speed --sensor mono --range 2 --accel 10", "missing --frame-rate"},
      {"sensitivity --sensor event --range 2 --focal-px 305 --accel 10", "sensitivity: an event camera"},
      {"plot c7 --out x.png", "unknown figure 'c7'"},
      {"plot c3", "missing --out"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult r = run_swiftlet("latency " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, StartsWith("swiftlet: error: ")) << args;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << "\n" << r.output;
    EXPECT_EQ(run_stdout("latency " + args).output, "") << args;  // nothing on stdout
  }
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0; }

TEST(LatencyPlot, EveryFigureIsAPngWithItsCurves) {
  if (!have_matplotlib()) GTEST_SKIP() << "no matplotlib for /usr/bin/python3 (Debian: python3-matplotlib)";
  const auto dir = fresh_dir("latency_plot");
  for (const std::string fig : {"c3", "c4", "c5", "c10"}) {
    const auto png = dir / ("fig_" + fig + ".png");
    const RunResult r = run_swiftlet("latency plot " + fig + " --out " + png.string());
    ASSERT_EQ(r.exit_code, 0) << fig << "\n" << r.output;
    ASSERT_TRUE(std::filesystem::exists(png)) << fig;
    EXPECT_GT(std::filesystem::file_size(png), 20000u) << fig;  // drawn curves, not an empty canvas
    std::ifstream in(png, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << fig;
    const auto spec = read_json(dir / ("fig_" + fig + ".json"));
    EXPECT_EQ(spec["figure"], fig);
    EXPECT_FALSE(spec["panels"].empty());
    EXPECT_TRUE(std::filesystem::exists(dir / ("fig_" + fig + ".csv")));
  }
  // The curves are the model's: Fig. C.5 at −100 % latency is s / t_s, +25 % over 10 m/s.
  std::ifstream csv(dir / "fig_c5.csv");
  std::string line;
  bool found = false;
  while (std::getline(csv, line)) {
    if (line.rfind("latency τ,-100,", 0) == 0) {
      EXPECT_NEAR(std::stod(line.substr(line.rfind(',') + 1)), 25.0, 1e-9);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // A malformed curve file is the plotter's bad input (exit 2), named.
  std::ofstream(dir / "fig_c3.csv") << "series,x,y\ns2_u10,1,notanumber\n";
  const std::string cmd = "/usr/bin/python3 " + std::string(SWIFTLET_SOURCE_DIR) + "/tools/latency/plot_latency.py " +
                          (dir / "fig_c3.json").string() + " --out " + (dir / "broken.png").string() + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "broken.png"));
}

}  // namespace
}  // namespace swiftlet::testing
