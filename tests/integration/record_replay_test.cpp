// SPDX-License-Identifier: Apache-2.0
// Recording, replay and report through the real binary: a recorded hover replays to identical
// outputs, corrupt and truncated logs are rejected with the byte offset (exit 2), a process
// killed mid-flight leaves a log readable up to its last complete chunk, and the report plots.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <vector>
#include <random>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "core/mcap/mcap_reader.hpp"
#include "core/clock.hpp"
#include "core/msg/time.hpp"
#include "../support/run_swiftlet.hpp"
#include "read_summary.hpp"

namespace swiftlet::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kShortHover =
    "sim hover --seed 4 --set hover.idle_s=0.3 --set hover.takeoff_height_m=0.6 --set hover.takeoff_time_s=1.0 "
    "--set hover.hover_time_s=0.5 --set hover.land_time_s=0.8 ";

std::map<std::string, size_t> topic_counts(const mcap::LogContents& log) {
  std::map<uint16_t, std::string> names;
  for (const auto& c : log.channels) names[c.id] = c.topic;
  std::map<std::string, size_t> n;
  for (const auto& m : log.messages) ++n[names[m.channel_id]];
  return n;
}

TEST(RecordReplay, RecordedHoverReplaysToIdenticalOutputs) {
  const auto dir = fresh_dir("rec");
  const RunResult sim = run_swiftlet(kShortHover + "--record --out " + dir.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  mcap::LogContents log;
  mcap::ReadError err;
  ASSERT_TRUE(mcap::read_log((dir / "log.mcap").string(), log, err)) << err.offset << ": " << err.what;
  const auto counts = topic_counts(log);
  const auto summary = read_summary(dir);
  // Every sensor and pipeline channel is there, at its rate, and nothing was dropped.
  for (const char* topic : {"/config", "/imu", "/pose", "/estimate", "/rate_command", "/motor_command", "/reference",
                            "/mission_status", "/truth"}) {
    EXPECT_GT(counts.count(topic) ? counts.at(topic) : 0u, 0u) << topic;
  }
  EXPECT_EQ(counts.at("/imu"), summary["channels"]["imu->ekf"]["pushed"].get<size_t>());
  // Foxglove's 3D panel: truth and estimate also as foxglove.PoseInFrame in frame "world".
  EXPECT_EQ(counts.at("/truth_pose"), counts.at("/truth"));
  EXPECT_EQ(counts.at("/estimate_pose"), counts.at("/estimate"));
  EXPECT_EQ(counts.at("/reference_pose"), counts.at("/reference"));  // the reference as positions
  std::map<uint16_t, std::string> schema_of;
  for (const auto& sc : log.schemas) schema_of[sc.id] = sc.name;
  std::map<uint16_t, std::string> topic_of;
  for (const auto& c : log.channels) {
    topic_of[c.id] = c.topic;
    if (c.topic == "/truth_pose" || c.topic == "/estimate_pose" || c.topic == "/reference_pose") {
      EXPECT_EQ(schema_of[c.schema_id], "foxglove.PoseInFrame");
    }
  }
  for (const auto& m : log.messages) {
    if (topic_of[m.channel_id] != "/estimate_pose") continue;
    const auto j = nlohmann::json::parse(m.data);
    EXPECT_EQ(j["frame_id"], "world");
    EXPECT_TRUE(j["pose"]["orientation"].contains("w") && j["timestamp"].contains("nsec")) << j.dump();
    break;
  }
  EXPECT_EQ(counts.at("/motor_command"), summary["tasks"]["rate_loop"]["runs"].get<size_t>());
  for (const auto& [name, ch] : summary["channels"].items()) EXPECT_EQ(ch["dropped"].get<int>(), 0) << name;

  const auto out = fresh_dir("replay");
  const RunResult replay = run_swiftlet("replay " + (dir / "log.mcap").string() + " --out " + out.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  const auto diff = read_json(out / "replay_diff.json");
  for (const auto& [topic, d] : diff.items()) {
    EXPECT_TRUE(d["identical"].get<bool>()) << topic << ": " << d.dump();
    EXPECT_GT(d["compared"].get<int>(), 0) << topic;
  }
  EXPECT_TRUE(read_json(out / "summary.json")["success"].get<bool>());
}

// Camera mode: the forward fisheye's frames are recorded where they enter the gap detector, and
// the replay feeds them back: the gap poses and everything downstream come out bit-identical.
TEST(RecordReplay, RecordedGapCameraFlightReplaysItsFramesToIdenticalOutputs) {
  const auto dir = fresh_dir("rec_gap");
  const RunResult sim = run_swiftlet("sim gap --seed 5 --set duration_s=2.5 --record --out " + dir.string());
  ASSERT_EQ(sim.exit_code, 1) << sim.output;  // the time limit ends it before the traverse
  const auto summary = read_summary(dir);
  ASSERT_GT(summary["channels"]["record:/camera"]["pushed"].get<int>(), 60);
  // The gap is drawn in Foxglove's 3D panel: one foxglove.SceneUpdate on /scene, opening and frame.
  {
    mcap::LogContents log;
    mcap::ReadError err;
    ASSERT_TRUE(mcap::read_log((dir / "log.mcap").string(), log, err)) << err.what;
    std::map<uint16_t, std::string> schema_of;
    for (const auto& sc : log.schemas) schema_of[sc.id] = sc.name;
    int scenes = 0;
    for (const auto& c : log.channels) {
      if (c.topic != "/scene") continue;
      EXPECT_EQ(schema_of[c.schema_id], "foxglove.SceneUpdate");
      for (const auto& m : log.messages) {
        if (m.channel_id != c.id) continue;
        ++scenes;
        const auto j = nlohmann::json::parse(m.data);
        ASSERT_EQ(j["entities"].size(), 1u);
        EXPECT_EQ(j["entities"][0]["id"], "gap");
        EXPECT_EQ(j["entities"][0]["frame_id"], "world");
        ASSERT_EQ(j["entities"][0]["lines"].size(), 2u);
        EXPECT_EQ(j["entities"][0]["lines"][0]["points"].size(), 4u);
      }
    }
    EXPECT_EQ(scenes, 1);
  }
  EXPECT_EQ(summary["channels"]["record:/camera"]["dropped"].get<int>(), 0);
  const auto out = fresh_dir("replay_gap");
  const RunResult replay = run_swiftlet("replay " + (dir / "log.mcap").string() + " --out " + out.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  const auto diff = read_json(out / "replay_diff.json");
  ASSERT_TRUE(diff.contains("/gap_pose")) << diff.dump();
  EXPECT_GT(diff["/gap_pose"]["compared"].get<int>(), 30);
  for (const auto& [topic, d] : diff.items()) EXPECT_TRUE(d["identical"].get<bool>()) << topic << ": " << d.dump();
  fs::remove_all(dir);
  fs::remove_all(out);
}

// Moving things move in Foxglove's 3D panel: a landing log carries the pad on its platform as a
// foxglove.SceneUpdate entity on /scene_objects, every 100 ms of sim time, stamped with that time
// and driving along the platform's path.
TEST(RecordReplay, RecordedLandingDrawsThePadWhereThePlatformIs) {
  const auto dir = fresh_dir("rec_pad");
  const RunResult sim = run_swiftlet("sim landing --seed 2 --set duration_s=1.0 --set platform.speed_mps=2.5 --record --out " +
                                     dir.string());
  ASSERT_NE(sim.exit_code, 2) << sim.output;
  mcap::LogContents log;
  mcap::ReadError err;
  ASSERT_TRUE(mcap::read_log((dir / "log.mcap").string(), log, err)) << err.what;
  std::map<uint16_t, std::string> schema_of;
  for (const auto& sc : log.schemas) schema_of[sc.id] = sc.name;
  std::vector<std::pair<int64_t, Eigen::Vector3d>> pad;  // (stamp, position)
  for (const auto& c : log.channels) {
    if (c.topic != "/scene_objects") continue;
    EXPECT_EQ(schema_of[c.schema_id], "foxglove.SceneUpdate");
    for (const auto& m : log.messages) {
      if (m.channel_id != c.id) continue;
      const auto j = nlohmann::json::parse(m.data);
      ASSERT_EQ(j["entities"].size(), 1u);
      const auto& e = j["entities"][0];
      EXPECT_EQ(e["id"], "object_0");
      ASSERT_EQ(e["cubes"].size(), 1u);
      EXPECT_NEAR(e["cubes"][0]["size"]["x"].get<double>(), 1.5, 1e-9);  // the 150 cm pad (F.3)
      const int64_t stamp = e["timestamp"]["sec"].get<int64_t>() * kNsPerS + e["timestamp"]["nsec"].get<int64_t>();
      EXPECT_EQ(stamp, static_cast<int64_t>(m.log_time_ns));
      const auto& p = e["cubes"][0]["pose"]["position"];
      pad.emplace_back(stamp, Eigen::Vector3d(p["x"], p["y"], p["z"]));
    }
  }
  ASSERT_GE(pad.size(), 10u);  // 10 Hz over the second flown
  EXPECT_EQ(pad[1].first - pad[0].first, 100 * kNsPerMs);
  // 2.5 m/s: 0.25 m between two poses 100 ms apart.
  EXPECT_NEAR((pad[1].second - pad[0].second).norm(), 0.25, 0.01);
}

// A run's folder holds only that run's outputs: a recorded gap flight's log does not survive a
// later hover run into the same folder (the report would draw the old flight), and a replay
// cannot overwrite the log it reads.
TEST(RecordReplay, ARunLeavesNoStaleOutputsOfThePreviousOne) {
  const auto dir = fresh_dir("stale");
  ASSERT_EQ(run_swiftlet(kShortHover + "--record --trace --out " + dir.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(dir / "log.mcap"));
  ASSERT_EQ(run_swiftlet(kShortHover + "--out " + dir.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "log.mcap"));
  EXPECT_FALSE(fs::exists(dir / "trace.json"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  ASSERT_EQ(run_swiftlet(kShortHover + "--record --out " + dir.string()).exit_code, 0);
  const RunResult r = run_swiftlet("replay " + (dir / "log.mcap").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("which this run would overwrite"));
  EXPECT_TRUE(fs::exists(dir / "log.mcap"));
  fs::remove_all(dir);
}

TEST(RecordReplay, ChangedParametersAreCaughtByTheDiff) {
  // The replay must be able to fail: edit the recorded configuration and the outputs change.
  const auto dir = fresh_dir("rec_edit");
  ASSERT_EQ(run_swiftlet(kShortHover + "--record --out " + dir.string()).exit_code, 0);
  const auto out = fresh_dir("replay_edit");
  const RunResult r = run_swiftlet("replay " + (dir / "log.mcap").string() + " --out " + out.string() +
                                   " --set position_controller.k_p=[7,7,9]");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const auto diff = read_json(out / "replay_diff.json");
  EXPECT_FALSE(diff["/rate_command"]["identical"].get<bool>());
  // Where it first differs: the recorded message's index and log time; by how much, as a number.
  EXPECT_TRUE(diff["/rate_command"]["first_mismatch"].contains("log_time_ns")) << diff["/rate_command"].dump();
  EXPECT_GT(diff["/rate_command"]["max_abs_diff"].get<double>(), 0.0);
  EXPECT_FALSE(diff["/rate_command"]["shapes_differ"].get<bool>());
  // Replay is open loop: the recorded sensors do not react to the new gains, so the EKF agrees.
  EXPECT_TRUE(diff["/estimate"]["identical"].get<bool>());
}

TEST(RecordReplay, CorruptAndTruncatedLogsGiveTheByteOffset) {
  const auto dir = fresh_dir("rec_bad");
  ASSERT_EQ(run_swiftlet(kShortHover + "--record --out " + dir.string()).exit_code, 0);
  const fs::path good = dir / "log.mcap";
  const auto size = fs::file_size(good);
  std::string bytes(size, '\0');
  std::ifstream(good, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(size));

  const fs::path truncated = dir / "truncated.mcap";
  std::ofstream(truncated, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(size / 2));
  RunResult r = run_swiftlet("replay " + truncated.string() + " --out " + (dir / "o1").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("byte "));
  EXPECT_THAT(r.output, HasSubstr(truncated.string()));

  std::string flipped = bytes;
  flipped[size / 3] = static_cast<char>(flipped[size / 3] ^ 0x10);
  const fs::path corrupt = dir / "corrupt.mcap";
  std::ofstream(corrupt, std::ios::binary).write(flipped.data(), static_cast<std::streamsize>(size));
  r = run_swiftlet("replay " + corrupt.string() + " --out " + (dir / "o2").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("byte "));

  const fs::path garbage = dir / "garbage.mcap";
  std::ofstream(garbage) << "this is not an mcap file";
  r = run_swiftlet("replay " + garbage.string() + " --out " + (dir / "o3").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_swiftlet("replay " + (dir / "missing.mcap").string() + " --out " + (dir / "o4").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// What @mcap/core's stream reader (tools/mcap-check) decodes of a torn log: messages per topic.
nlohmann::json official_streaming(const std::string& log) {
  const std::string cmd = "node " + std::string(SWIFTLET_SOURCE_DIR) + "/tools/mcap-check/check.mjs " + log + " --streaming 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return nullptr;
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  if (pclose(pipe) != 0) {
    ADD_FAILURE() << out << "\n(missing @mcap/core? run make deps)";
    return nullptr;
  }
  return nlohmann::json::parse(out);
}

// Data safety (issue 12): SIGKILL at random moments of long real-time flights. Each log reads
// back, with our streaming reader and with @mcap/core's, up to its last complete chunk, from the
// start without a hole, and what is lost is at most the open chunk: the kill's time on the log's
// clock (/clock: the release on CLOCK_MONOTONIC, shared with this process) less the newest IMU
// sample recovered is under the 0.5 s chunk period plus 0.15 s (the recorder's 20 ms drain, the
// zstd chunk write, and a loaded machine's scheduling). SWIFTLET_KILLS sets the number of kills
// (5 here; `make kill-loop` runs 50).
TEST(RecordReplay, KilledAtRandomMomentsLosesAtMostTheOpenChunk) {
  const char* env = std::getenv("SWIFTLET_KILLS");
  const int kills = env != nullptr ? std::max(1, std::atoi(env)) : 5;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> after_s(1.2, 6.0);
  double worst_loss_s = 0.0;
  for (int k = 0; k < kills; ++k) {
    SCOPED_TRACE("kill " + std::to_string(k));
    const auto dir = fresh_dir("rec_kill_" + std::to_string(k));
    const std::string out = dir.string();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(SWIFTLET_BINARY, SWIFTLET_BINARY, "sim", "hover", "--realtime", "--record", "--out", out.c_str(), "--set",
            "hover.hover_time_s=30", "--set", "duration_s=40", "--log-level", "warn", static_cast<char*>(nullptr));
      _exit(127);
    }
    // Kill a random time after the log is opened (past the first chunk, however slowly this
    // machine starts the run).
    for (int i = 0; i < 400; ++i) {
      std::error_code ec;
      if (std::filesystem::file_size(dir / "log.mcap", ec) > 0 && !ec) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(after_s(rng)));
    const int64_t killed_at_ns = monotonic_now_ns();
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));

    mcap::ReadError stopped;
    const mcap::LogContents log = mcap::read_log_streaming((dir / "log.mcap").string(), stopped);
    EXPECT_FALSE(log.complete);
    EXPECT_FALSE(stopped.what.empty());  // it says where the file ends
    std::map<uint16_t, std::string> names;
    for (const auto& c : log.channels) names[c.id] = c.topic;
    int64_t epoch_ns = -1;
    std::vector<uint64_t> imu_ns;
    for (const auto& m : log.messages) {
      const std::string& topic = names[m.channel_id];
      if (topic == "/clock") epoch_ns = nlohmann::json::parse(m.data)["monotonic_epoch_ns"].get<int64_t>();
      if (topic == "/imu") imu_ns.push_back(m.log_time_ns);
    }
    ASSERT_GE(epoch_ns, 0) << "no /clock in the log";
    ASSERT_GT(imu_ns.size(), 400u);
    // No hole: the 1 kHz IMU samples are all there from the first to the newest recovered.
    std::sort(imu_ns.begin(), imu_ns.end());
    const double span_ms = static_cast<double>(imu_ns.back() - imu_ns.front()) * 1e-6;
    EXPECT_GE(static_cast<double>(imu_ns.size()), 0.99 * span_ms) << "samples missing inside the log";
    const double loss_s = static_cast<double>(killed_at_ns - epoch_ns - static_cast<int64_t>(imu_ns.back())) * 1e-9;
    EXPECT_LT(loss_s, 0.65) << "lost more than the open chunk";
    EXPECT_GT(loss_s, 0.0);
    worst_loss_s = std::max(worst_loss_s, loss_s);
    // The official reader decodes the same messages up to the torn chunk.
    const nlohmann::json official = official_streaming((dir / "log.mcap").string());
    ASSERT_FALSE(official.is_null());
    EXPECT_EQ(official["messages"].get<size_t>(), log.messages.size());
    EXPECT_EQ(official["per_channel"]["/imu"].get<size_t>(), imu_ns.size());
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);  // 50 kills' logs would fill a small disk
  }
  RecordProperty("kills", kills);
  RecordProperty("worst_loss_ms", std::to_string(1e3 * worst_loss_s));
  std::cout << kills << " kills: at most " << 1e3 * worst_loss_s << " ms of flight lost\n";
}

TEST(Report, PlotsARecordedRun) {
  const auto dir = fresh_dir("report");
  ASSERT_EQ(run_swiftlet(kShortHover + "--record --out " + dir.string()).exit_code, 0);
  const RunResult r = run_swiftlet("report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* png : {"position.png", "path.png", "errors.png", "task_exec.png", "latency.png", "modes.png"}) {
    const fs::path p = dir / "report" / png;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 10'000u) << p;
  }
  EXPECT_EQ(run_swiftlet("report " + (dir / "nope").string()).exit_code, 2);
}

}  // namespace
}  // namespace swiftlet::testing
