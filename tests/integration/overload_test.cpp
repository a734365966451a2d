// SPDX-License-Identifier: Apache-2.0
// Overload (issue 12) in the real-time runtime: an event storm (30x the scene's events) makes the
// event detector shed load — its input queue drops packets, counted — while the rate loop keeps
// every deadline; a stalled recorder (a slow disk) drops log messages, counted, while no flight
// task waits on it and the log stays readable. Deadlines are asserted only where SCHED_FIFO was
// granted (without it the OS promises nothing; the numbers are recorded either way);
// tools/overload-ramp.py ramps the storm against cyclictest in the same window.
#include <gtest/gtest.h>

#include <string>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

nlohmann::json fly(const std::string& name, const std::string& args) {
  const auto dir = fresh_dir(name);
  const RunResult r = run_swiftlet(args + " --log-level warn --out " + dir.string());
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  return read_json(dir / "summary.json");
}

void expect_rate_loop_on_time(const nlohmann::json& s) {
  const auto& rl = s["tasks"]["rate_loop"];
  ::testing::Test::RecordProperty("rate_loop_overruns", std::to_string(rl["overruns"].get<uint64_t>()));
  ::testing::Test::RecordProperty("rate_loop_lateness_p99_us", std::to_string(rl["lateness_us"]["p99"].get<double>()));
  if (s["realtime_scheduling"].get<bool>()) {
    EXPECT_EQ(rl["overruns"].get<uint64_t>(), 0u);
  } else {
    std::cout << "SCHED_FIFO not granted: rate-loop overruns " << rl["overruns"] << " recorded, not asserted\n";
  }
}

TEST(Overload, AnEventStormIsShedByTheDetectorNotTheRateLoop) {
  const nlohmann::json s = fly("overload_storm",
                               "sim dodge --realtime --seed 1 --set duration_s=6 --set fault.event_storm.at_s=1 "
                               "--set fault.event_storm.for_s=4 --set fault.event_storm.factor=30");
  EXPECT_GT(s["faults"]["storm_events"].get<uint64_t>(), 1'000'000u);
  uint64_t pushed = 0, dropped = 0;
  for (const auto& [name, c] : s["channels"].items()) {
    if (name.rfind("sim_event_camera->event_detector", 0) == 0) {
      pushed += c["pushed"].get<uint64_t>();
      dropped += c["dropped"].get<uint64_t>();
    }
  }
  EXPECT_GT(dropped, 0u) << "a 30x storm must overflow the detector's input";
  // What was not dropped was processed (all but what the queue still held at the end).
  EXPECT_LE(s["event_detector"]["packets"].get<uint64_t>(), pushed);
  EXPECT_GT(s["event_detector"]["packets"].get<uint64_t>(), pushed / 2);
  // Not asserted: whether the vehicle survives. A 30x uniform-noise storm makes false obstacles
  // that the avoidance dodges, and during take-off those evasions can flip it (README, faults).
  expect_rate_loop_on_time(s);
}

TEST(Overload, AStalledRecorderDropsAndCountsAndBlocksNoFlightTask) {
  const auto dir = fresh_dir("overload_recorder");
  const RunResult r = run_swiftlet(
      "sim hover --realtime --record --seed 1 --set fault.recorder_stall.at_s=4 --set fault.recorder_stall.for_s=3 "
      "--set fault.recorder_stall.ms=400 --log-level warn --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;  // the flight is not disturbed: no failsafe, success
  const nlohmann::json s = read_summary(dir);
  uint64_t dropped = 0;
  for (const auto& [name, c] : s["channels"].items()) {
    if (name.rfind("record:", 0) == 0) dropped += c["dropped"].get<uint64_t>();
  }
  EXPECT_GT(dropped, 1000u) << "3 s of a stalled recorder must overflow its queues";
  EXPECT_GT(s["tasks"]["recorder"]["overruns"].get<uint64_t>(), 0u);
  EXPECT_EQ(s["tasks"]["recorder"]["deadline_storms"].get<uint64_t>(), 0u) << "a file writer is no flight deadline";
  EXPECT_EQ(s["failsafe"]["engagements"].get<int>(), 0);
  for (const char* task : {"sensor_io", "rate_loop", "ekf", "controller", "mission"}) {
    EXPECT_EQ(s["tasks"][task]["deadline_storms"].get<uint64_t>(), 0u) << task;
  }
  expect_rate_loop_on_time(s);
  // The log is complete and readable by the official reader.
  const std::string cmd = "node " + std::string(SWIFTLET_SOURCE_DIR) + "/tools/mcap-check/check.mjs " +
                          (dir / "log.mcap").string() + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

}  // namespace
}  // namespace swiftlet::testing
