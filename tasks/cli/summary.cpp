// SPDX-License-Identifier: Apache-2.0
#include "tasks/cli/summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <variant>

#include "core/heap.hpp"
#include "pipelines/mission/speed_governor.hpp"
#include "tasks/flight_graph.hpp"

namespace swiftlet::cli {

nlohmann::ordered_json histogram_us(const Histogram& h) {
  return {{"count", h.count()},
          {"p50", ns_to_us(h.quantile(0.5))},
          {"p99", ns_to_us(h.quantile(0.99))},
          {"max", ns_to_us(h.max())}};
}

nlohmann::ordered_json histogram_buckets_us(const Histogram& h) {
  nlohmann::ordered_json upper = nlohmann::ordered_json::array(), count = nlohmann::ordered_json::array();
  for (int b = 0; b < Histogram::kBuckets; ++b) {
    if (h.bucket_count(b) == 0) continue;
    upper.push_back(ns_to_us(std::min(Histogram::bucket_upper(b), h.max())));
    count.push_back(h.bucket_count(b));
  }
  return {{"upper_us", upper}, {"count", count}, {"p50", ns_to_us(h.quantile(0.5))}, {"p99", ns_to_us(h.quantile(0.99))},
          {"max", ns_to_us(h.max())}};
}

nlohmann::ordered_json make_histograms(const RuntimeBase& runtime, const std::map<std::string, const Histogram*>& latencies) {
  nlohmann::ordered_json tasks = nlohmann::ordered_json::object();
  for (const auto& e : runtime.entries()) {
    tasks[e.task->spec().name] = {{"exec_us", histogram_buckets_us(e.stats.exec_ns)},
                                  {"lateness_us", histogram_buckets_us(e.stats.lateness_ns)}};
  }
  nlohmann::ordered_json lat = nlohmann::ordered_json::object();
  for (const auto& [name, h] : latencies) lat[name] = histogram_buckets_us(*h);
  return {{"tasks", tasks}, {"latency_us", lat}};
}

nlohmann::ordered_json make_summary(const RunInfo& info, const nlohmann::ordered_json& metrics, const RuntimeBase& runtime,
                            const std::map<std::string, const Histogram*>& latencies,
                            const std::vector<const ChannelBase*>& channels) {
  nlohmann::ordered_json j;
  j["schema"] = "swiftlet.summary/1";
  j["mission"] = info.mission;
  j["seed"] = info.seed;
  j["success"] = info.success;
  j["failure_reason"] = info.failure_reason.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(info.failure_reason);
  j["sim_time_s"] = info.sim_time_s;
  j["wall_time_s"] = info.wall_time_s;
  j["realtime_factor"] = info.wall_time_s > 0 ? info.sim_time_s / info.wall_time_s : 0.0;
  j["runtime"] = info.runtime;
  j["realtime_scheduling"] = info.realtime_scheduling;
  j["metrics"] = metrics;
  // The flight graph's tasks, and apart from them the simulated world's (plant, sensor models,
  // scorer): those are the simulator's cost, not the flight stack's.
  nlohmann::ordered_json tasks = nlohmann::ordered_json::object();
  nlohmann::ordered_json sim_tasks = nlohmann::ordered_json::object();
  for (const auto& e : runtime.entries()) {
    const TaskSpec& spec = e.task->spec();
    nlohmann::ordered_json t;
    if (const auto* p = std::get_if<Periodic>(&spec.trigger)) {
      t["period_us"] = ns_to_us(p->period_ns);
    } else {
      t["period_us"] = nullptr;
    }
    t["priority"] = spec.priority;
    t["runs"] = e.stats.runs;
    t["overruns"] = e.stats.overruns;
    t["missed"] = e.stats.missed;
    t["deadline_storms"] = e.stats.deadline_storms;
    if (spec.io) t["io"] = true;  // writes files; allocates by design (TaskSpec::io)
    // Heap allocations in the task's steps after its first second (and in it), when this build
    // counts them (core/heap.hpp); null otherwise (sanitizer builds).
    if (heap::counting()) {
      t["allocations"] = e.stats.allocations;
      t["startup_allocations"] = e.stats.startup_allocations;
    } else {
      t["allocations"] = nullptr;
      t["startup_allocations"] = nullptr;
    }
    t["exec_us"] = histogram_us(e.stats.exec_ns);
    t["lateness_us"] = histogram_us(e.stats.lateness_ns);
    (spec.world ? sim_tasks : tasks)[spec.name] = t;
  }
  j["tasks"] = tasks;
  if (!sim_tasks.empty()) j["sim_tasks"] = sim_tasks;
  nlohmann::ordered_json lat = nlohmann::ordered_json::object();
  for (const auto& [name, h] : latencies) lat[name] = histogram_us(*h);
  j["latency_us"] = lat;
  nlohmann::ordered_json ch = nlohmann::ordered_json::object();
  for (const auto* c : channels) ch[c->name()] = {{"pushed", c->pushed()}, {"dropped", c->dropped()}};
  j["channels"] = ch;
  return j;
}

bool prepare_run_dir(const std::string& dir, const std::string& keep, std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = "--out " + dir + ": cannot create directory (" + ec.message() + ")";
    return false;
  }
  static const char* const kOutputs[] = {"summary.json", "histograms.json", "params.txt",   "log.mcap",
                                         "trace.json",   "replay_diff.json", "trajectory.csv", "report"};
  for (const char* name : kOutputs) {
    const fs::path p = fs::path(dir) / name;
    if (!keep.empty() && fs::exists(p, ec) && fs::equivalent(p, keep, ec)) {
      error = "--out " + dir + ": holds " + keep + ", which this run would overwrite: choose another folder";
      return false;
    }
  }
  for (const char* name : kOutputs) fs::remove_all(fs::path(dir) / name, ec);
  return true;
}

bool write_json(const std::string& path, const nlohmann::ordered_json& j) {
  std::ofstream out(path);
  if (!out) return false;
  out << j.dump(2) << '\n';
  return static_cast<bool>(out);
}


namespace {
// A detector's per-frame arena (core/heap.hpp); null when its frames are processed on the heap.
nlohmann::ordered_json arena_json(const heap::Arena* arena) {
  if (arena == nullptr) return nullptr;
  const heap::Arena::Stats s = arena->stats();
  return {{"capacity_mb", static_cast<double>(s.capacity_bytes) / (1024.0 * 1024.0)},
          {"high_water_mb", static_cast<double>(s.high_water_bytes) / (1024.0 * 1024.0)},
          {"allocations", s.allocations},
          {"overflows", s.overflows},
          {"resets", s.resets},
          {"held_over", s.held_over},
          {"held_blocks", s.held_blocks}};
}
}  // namespace

void add_flight_blocks(const tasks::FlightGraph& flight, nlohmann::ordered_json& summary) {
  {
    const auto& h = flight.ekf_task().health();
    const auto& c = h.counters();
    summary["estimator"] = {{"health", msg::to_string(h.health())},
                            {"rejection_runs", c.rejection_runs},
                            {"reinitializations", c.reinitializations},
                            {"dead_reckoning_entries", c.dead_reckoning_entries},
                            {"lost_entries", c.lost_entries}};
    const mission::FailsafeOverlay& fs = flight.failsafe();
    summary["failsafe"] = {{"engagements", fs.engagements()},
                           {"cause", mission::to_string(fs.cause())},
                           {"phase", mission::to_string(fs.phase())},
                           {"engaged_at_s", fs.engaged_at_ns() >= 0 ? nlohmann::ordered_json(ns_to_s(fs.engaged_at_ns()))
                                                                     : nlohmann::ordered_json(nullptr)}};
    summary["mission_arena"] = arena_json(&flight.mission_task().arena());
  }
  if (const tasks::MpcTask* mpc = flight.mpc()) {
    const auto& st = mpc->stats();
    summary["mpc"] = {{"solves", st.solves},
                      {"failures", st.failures},
                      {"fallback_ticks", st.fallback_ticks},
                      {"fallback_entries", st.fallback_entries},
                      {"non_finite", st.non_finite},
                      {"overruns", st.overruns},
                      {"solve_us", histogram_us(st.solve_ns)},
                      {"feedback_us", histogram_us(st.feedback_ns)},
                      {"qp_iterations_mean", st.solves > 0 ? static_cast<double>(st.qp_iterations) / static_cast<double>(st.solves) : 0.0}};
  }
  if (const tasks::GapDetectorTask* gap = flight.gap_detector()) {
    const auto& st = gap->stats();
    summary["gap_detector"] = {{"frames", st.frames},
                               {"detections", st.detections},
                               {"from_roi", st.from_roi},
                               {"detect_us", histogram_us(st.detect_ns)},
                               {"vio_poses_dropped", flight.ekf_task().vio_poses_dropped()},
                               {"arena", arena_json(gap->arena())}};
  }
  if (const tasks::TagDetectorTask* tag = flight.tag_detector()) {
    const auto& st = tag->stats();
    summary["tag_detector"] = {{"frames", st.frames},
                               {"detections", st.detections},
                               {"rejected", st.rejected},
                               {"no_estimate", st.no_estimate},
                               {"detect_us", histogram_us(st.detect_ns)},
                               {"arena", arena_json(tag->arena())}};
  }
  if (const tasks::EventDetectorTask* ev = flight.event_detector()) {
    const auto& st = ev->stats();
    summary["event_detector"] = {{"cameras", ev->cameras()},
                                 {"packets", st.packets},
                                 {"events", st.events},
                                 {"detections", st.detections},
                                 {"obstacles", st.obstacles},
                                 {"stereo_matches", st.stereo_matches},
                                 {"wrong_camera", st.wrong_camera},
                                 {"process_us", histogram_us(st.process_ns)}};
  }
  if (const tasks::AvoidanceTask* av = flight.avoidance()) {
    const auto& st = av->stats();
    summary["avoidance"] = {{"detections", st.detections},
                            {"no_estimate", st.no_estimate},
                            {"obstacles", st.obstacles},
                            {"commands", st.commands},
                            {"activations", st.activations},
                            {"evasions", st.evasions},
                            {"delayed", st.delayed},
                            {"delay_dropped", st.delay_dropped}};
  }
  if (const mission::SpeedGovernor* gov = flight.mission_logic().speed_governor()) {
    // The latency-aware cap (App. C, C.9): its inputs and where it stood at the end; JSON has no
    // infinity, so "no cap yet" is null.
    const auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    const mission::SpeedGovernorParams& p = gov->params();
    const mission::SpeedGovernor::State& st = gov->state();
    summary["governor"] = {{"range_m", p.range_m},
                           {"accel_mps2", p.accel_mps2},
                           {"radius_m", p.radius_m},
                           {"sensor_latency_s", p.sensor_latency_s},
                           {"window_s", p.window_s},
                           {"quantile", p.quantile},
                           {"margin", p.margin},
                           {"samples", st.samples},
                           {"latency_q_s", st.latency_q_s},
                           {"tau_s", st.tau_s},
                           {"v_bar_mps", finite(st.v_bar_mps)},
                           {"cap_mps", finite(st.cap_mps)},
                           {"lowest_cap_mps", finite(flight.mission_logic().lowest_speed_cap_mps())}};
  }
}

}  // namespace swiftlet::cli
