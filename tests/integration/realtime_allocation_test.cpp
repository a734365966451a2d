// SPDX-License-Identifier: Apache-2.0
// No heap allocation on the real-time path, measured (issue 12): every mission flies in the
// real-time runtime (one thread per task) for a few seconds, and every flight task's steps after
// its first second allocate nothing — counted per task thread by the malloc hook (core/heap.hpp).
// The detectors and the mission's planning take their frames' and steps' memory from arenas; the
// baseline (the detectors' arenas off) shows the count is real. The lockstep mission tests check
// the same counts over whole flights (read_summary.hpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

#if SWIFTLET_MALLOC_HOOK
namespace swiftlet::testing {
namespace {

const std::vector<std::string> kMissions = {"hover",   "gap",        "pampc_circle", "pampc_hover_to_hover",
                                            "pampc_darkness", "track", "landing",      "dodge",
                                            "fold_hover", "fold_circle", "fold_gap",   "tour"};

nlohmann::json fly_realtime(const std::string& mission, const std::string& sets = "") {
  const auto dir = fresh_dir("rt_alloc_" + mission);
  // 6 s of wall-clock flight: the start-up second, then five of steady state (the detectors see
  // tens of frames). Exit 1 (the mission not finished in 6 s) is expected; 2 is not.
  const RunResult r = run_swiftlet("sim " + mission + " --realtime --seed 3 --set duration_s=6 " + sets +
                                   " --log-level warn --out " + dir.string());
  EXPECT_NE(r.exit_code, 2) << r.output;
  return read_json(dir / "summary.json");
}

TEST(RealtimeAllocations, TheMissionListIsEveryMission) {
  const RunResult r = run_stdout("missions --json");
  ASSERT_EQ(r.exit_code, 0);
  std::vector<std::string> names;
  for (const auto& m : nlohmann::json::parse(r.output)) names.push_back(m["name"]);
  EXPECT_EQ(names, kMissions) << "a new mission needs its real-time allocation run here";
}

class RealtimeMissionAllocations : public ::testing::TestWithParam<std::string> {};

TEST_P(RealtimeMissionAllocations, FlightTasksAllocateNothingAfterStartUp) {
  const nlohmann::json s = fly_realtime(GetParam());
  ASSERT_EQ(s["runtime"], "realtime");
  ASSERT_TRUE(s["tasks"].contains("rate_loop"));
  EXPECT_GT(s["tasks"]["rate_loop"]["runs"].get<uint64_t>(), 4000u);
  for (const auto& [task, t] : s["tasks"].items()) {
    ASSERT_FALSE(t["allocations"].is_null()) << task << ": this build does not count allocations";
    if (t.value("io", false)) continue;  // a file writer (TaskSpec::io); none in this run
    EXPECT_EQ(t["allocations"].get<uint64_t>(), 0u) << GetParam() << ": " << task;
    RecordProperty(task + "_startup_allocations", std::to_string(t["startup_allocations"].get<uint64_t>()));
  }
  for (const char* detector : {"tag_detector", "gap_detector"}) {
    if (!s.contains(detector)) continue;
    EXPECT_GT(s[detector]["frames"].get<uint64_t>(), 20u) << detector;
    const auto& arena = s[detector]["arena"];
    ASSERT_FALSE(arena.is_null()) << detector;
    EXPECT_EQ(arena["overflows"].get<uint64_t>(), 0u) << detector;
    EXPECT_GT(arena["allocations"].get<uint64_t>(), 0u) << detector;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMission, RealtimeMissionAllocations, ::testing::ValuesIn(kMissions),
                         [](const ::testing::TestParamInfo<std::string>& mission) { return mission.param; });

// Recording and tracing add the file writers (which allocate, TaskSpec::io); the flight tasks
// only push into their lock-free queues.
TEST(RealtimeAllocations, RecordingAndTracingLeaveTheFlightTasksAllocationFree) {
  const nlohmann::json s = fly_realtime("landing", "--record --trace");
  ASSERT_TRUE(s["tasks"].contains("recorder"));
  EXPECT_TRUE(s["tasks"]["recorder"]["io"].get<bool>());
  EXPECT_GT(s["tasks"]["recorder"]["allocations"].get<uint64_t>(), 0u);
  for (const auto& [task, t] : s["tasks"].items()) {
    if (!t.value("io", false)) {
      EXPECT_EQ(t["allocations"].get<uint64_t>(), 0u) << task;
    }
  }
}

// The baseline: the same flight with the detectors' frames on the heap allocates on every frame.
TEST(RealtimeAllocations, DetectorsWithoutTheirArenasAllocatePerFrame) {
  const nlohmann::json gap = fly_realtime("gap", "--set gap_detector.arena_mb=0");
  EXPECT_GT(gap["tasks"]["gap_detector"]["allocations"].get<uint64_t>(), 1000u);
  EXPECT_TRUE(gap["gap_detector"]["arena"].is_null());
  const nlohmann::json landing = fly_realtime("landing", "--set tag_detector.arena_mb=0");
  EXPECT_GT(landing["tasks"]["tag_detector"]["allocations"].get<uint64_t>(), 1000u);
}

}  // namespace
}  // namespace swiftlet::testing
#endif  // SWIFTLET_MALLOC_HOOK
