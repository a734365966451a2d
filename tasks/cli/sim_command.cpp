// SPDX-License-Identifier: Apache-2.0
// `swiftlet sim MISSION`: load and validate the configuration, wire the sim graph, run it in the
// lockstep or real-time runtime, write summary.json (+ histograms.json, params.txt, log.mcap).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <variant>

#include <spdlog/spdlog.h>

#include "core/clock.hpp"
#include "core/param_loader.hpp"
#include "core/recorder.hpp"
#include "core/runtime.hpp"
#include "pipelines/mission/speed_governor.hpp"
#include "tasks/cli/commands.hpp"
#include "sim/sim_config.hpp"
#include "sim/sim_graph.hpp"
#include "tasks/cli/run_outputs.hpp"
#include "tasks/cli/summary.hpp"
#include "tasks/flow_stages.hpp"

namespace swiftlet::cli {

int run_sim(const SimArgs& args) {
  sim::SimConfig cfg;
  std::vector<std::string> errors;
  if (!sim::load_sim_config(config_dir(), args.mission, args.config_file, args.sets, cfg, errors)) {
    for (const auto& e : errors) std::cerr << "swiftlet: error: " << e << "\n";
    return kExitBadInput;
  }
  // The scheduling faults act on the real-time runtime's releases: lockstep has none to disturb.
  if (!args.realtime && (cfg.fault.clock_jitter.for_s > 0.0 || cfg.fault.missed_releases.for_s > 0.0)) {
    return bad_input("fault.clock_jitter and fault.missed_releases act on the real-time runtime: add --realtime");
  }
  std::string dir_error;
  if (!prepare_run_dir(args.out_dir, "", dir_error)) return bad_input(dir_error);
  {
    std::ofstream params(args.out_dir + "/params.txt");
    for (const auto& line : print_params(cfg)) params << line << "\n";
    for (const auto& line : print_params(cfg.flight.vehicle)) params << "vehicle." << line << "\n";
  }

  // Declared before the runtime, so they outlive it.
  RunOutputs outputs;
  std::string out_error;
  if (!outputs.open(args.out_dir, args.record, args.trace, out_error)) return bad_input(out_error);
  const auto attach_tracer = [&](RuntimeBase& rt) { outputs.attach(rt); };

  sim::SimGraph graph(cfg, args.seed, outputs.recorder());
  if (outputs.recorder() != nullptr) {
    // The configuration the flight graph runs with (as the world completed it).
    nlohmann::json config = sim::sim_config_to_json(graph.config());
    config["seed"] = args.seed;
    outputs.write_config(config);
  }
  spdlog::info("sim {} seed {} vehicle {} ({} runtime{})", cfg.mission(), args.seed, cfg.vehicle().name,
               args.realtime ? "real-time" : "lockstep", args.record ? ", recording" : "");
  spdlog::debug("{}", graph.describe());

  RunInfo info;
  info.mission = cfg.mission();
  info.seed = args.seed;
  const int64_t limit_ns = s_to_ns(cfg.duration_s);
  const int64_t wall0 = monotonic_now_ns();
  std::unique_ptr<RuntimeBase> runtime;
  MonotonicClock rt_clock;
  VirtualClock ls_clock;
  if (args.realtime) {
    auto rt = std::make_unique<RealtimeRuntime>(rt_clock, kNsPerMs);
    const sim::FaultParams& f = cfg.fault;
    RealtimeRuntime::ReleaseFaults release;
    if (f.clock_jitter.for_s > 0.0) {
      release.jitter_from_ns = s_to_ns(f.clock_jitter.at_s);
      release.jitter_to_ns = release.jitter_from_ns + s_to_ns(f.clock_jitter.for_s);
      release.jitter_max_ns = s_to_ns(f.clock_jitter.max_us * 1e-6);
    }
    if (f.missed_releases.for_s > 0.0) {
      release.skip_task = f.missed_releases.task;
      release.skip_from_ns = s_to_ns(f.missed_releases.at_s);
      release.skip_to_ns = release.skip_from_ns + s_to_ns(f.missed_releases.for_s);
    }
    rt->set_release_faults(release);
    rt->on_release([&outputs](int64_t epoch_ns) { outputs.write_clock(epoch_ns); });
    graph.add_to(*rt);
    if (!release.skip_task.empty()) {
      std::string names;
      bool found = false;
      for (const auto& e : rt->entries()) {
        if (!std::holds_alternative<Periodic>(e.task->spec().trigger)) continue;
        names += (names.empty() ? "" : ", ") + e.task->spec().name;
        found |= e.task->spec().name == release.skip_task;
      }
      if (!found) {
        return bad_input("fault.missed_releases.task: '" + release.skip_task + "' is not a periodic task of this run (" +
                         names + ")");
      }
    }
    attach_tracer(*rt);
    rt->run_for(limit_ns + kNsPerS, graph.stop);
    info.sim_time_s = ns_to_s(rt_clock.now_ns());
    info.runtime = "realtime";
    info.realtime_scheduling = rt->realtime_scheduling();
    runtime = std::move(rt);
  } else {
    auto ls = std::make_unique<LockstepRuntime>(ls_clock, kNsPerMs);
    graph.add_to(*ls);
    attach_tracer(*ls);
    info.sim_time_s = ns_to_s(ls->run_until(limit_ns + kNsPerS, graph.stop));
    info.runtime = "lockstep";
    runtime = std::move(ls);
  }
  info.wall_time_s = ns_to_s(monotonic_now_ns() - wall0);
  const sim::ScorerTask& scorer = graph.scorer();
  info.success = scorer.success();
  info.failure_reason = scorer.failure_reason();
  // A mission the failsafe ended did not do its job, however softly it came down (its phase
  // and the `truth` block say how it ended).
  if (const mission::FailsafeOverlay& fs = graph.flight().failsafe(); info.success && fs.engagements() > 0) {
    info.success = false;
    info.failure_reason = fmt::format("failsafe ({}) at {:.2f} s, ended {}", mission::to_string(fs.cause()),
                                      ns_to_s(fs.engaged_at_ns()), mission::to_string(fs.phase()));
  }
  const nlohmann::ordered_json metrics = scorer.metrics();

  std::vector<const ChannelBase*> channels = graph.channels();
  outputs.close(channels);
  const tasks::FlightGraph& flight = graph.flight();
  const std::map<std::string, const Histogram*> latencies = flight.latencies();
  auto summary = make_summary(info, metrics, *runtime, latencies, channels);
  add_flight_blocks(flight, summary);
  if (graph.faults().any_configured()) summary["faults"] = graph.faults().summary();
  summary["truth"] = graph.truth_summary();
  const nlohmann::json world = graph.world_summary();
  if (world.is_object()) {
    for (const auto& [name, block] : world.items()) summary[name] = block;
  }
  if (const nlohmann::json trace = outputs.trace_summary(); !trace.is_null()) summary["trace"] = trace;
  const std::string path = args.out_dir + "/summary.json";
  if (!write_json(path, summary) || !write_json(args.out_dir + "/histograms.json", make_histograms(*runtime, latencies))) {
    return bad_input(path + ": cannot write");
  }
  spdlog::info("{}: {} {}, sim {:.1f} s in {:.2f} s wall → {}", cfg.mission(),
               info.success ? "success" : "FAILED: " + info.failure_reason, metrics.dump(), info.sim_time_s,
               info.wall_time_s, path);
  return info.success ? kExitOk : kExitMissionFailed;
}

}  // namespace swiftlet::cli
