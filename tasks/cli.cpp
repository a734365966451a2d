// SPDX-License-Identifier: Apache-2.0
#include "tasks/cli.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "core/clock.hpp"
#include "core/logging.hpp"
#include "core/param_loader.hpp"
#include "core/runtime.hpp"
#include "tasks/sim_config.hpp"
#include "tasks/sim_graph.hpp"
#include "tasks/summary.hpp"

#ifndef SWIFTLET_CONFIG_DIR
#define SWIFTLET_CONFIG_DIR "config"
#endif

namespace swiftlet::tasks {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitMissionFailed = 1;
constexpr int kExitBadInput = 2;

struct SimArgs {
  std::string mission;
  std::string config_file;
  std::vector<std::string> sets;
  uint64_t seed = 1;
  std::string out_dir = "out";
  bool realtime = false;
  bool record = false;
  bool trace = false;
};

std::string config_dir() {
  if (const char* env = std::getenv("SWIFTLET_CONFIG_DIR")) return env;
  return SWIFTLET_CONFIG_DIR;
}

int bad_input(const std::string& message) {
  std::cerr << "swiftlet: error: " << message << "\n";
  return kExitBadInput;
}

nlohmann::ordered_json hover_metrics(const HoverScore& s) {
  return {{"pos_err_rms_m", s.pos_err_rms()},
          {"pos_err_max_m", s.max_err},
          {"hover_samples", s.hover_samples},
          {"landed", s.landed},
          {"crashed", s.crashed}};
}

int run_sim(const SimArgs& args) {
  if (args.record || args.trace) {
    return bad_input(std::string(args.record ? "--record" : "--trace") +
                     " is not available in this build yet (MCAP recording and tracing land with issue 02)");
  }
  SimConfig cfg;
  std::vector<std::string> errors;
  if (!load_sim_config(config_dir(), args.mission, args.config_file, args.sets, cfg, errors)) {
    for (const auto& e : errors) std::cerr << "swiftlet: error: " << e << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) return bad_input("--out " + args.out_dir + ": cannot create directory (" + ec.message() + ")");
  {
    std::ofstream params(args.out_dir + "/params.txt");
    for (const auto& line : print_params(cfg)) params << line << "\n";
    for (const auto& line : print_params(cfg.vehicle)) params << "vehicle." << line << "\n";
  }

  SimGraph graph(cfg, args.seed);
  spdlog::info("sim {} seed {} vehicle {} ({} runtime)", cfg.mission, args.seed, cfg.vehicle.name,
               args.realtime ? "real-time" : "lockstep");
  spdlog::debug("{}", graph.describe());

  RunInfo info;
  info.mission = cfg.mission;
  info.seed = args.seed;
  const int64_t limit_ns = s_to_ns(cfg.duration_s);
  const int64_t wall0 = monotonic_now_ns();
  std::unique_ptr<RuntimeBase> runtime;
  if (args.realtime) {
    static MonotonicClock clock;
    auto rt = std::make_unique<RealtimeRuntime>(clock, kNsPerMs);
    graph.add_to(*rt);
    rt->run_for(limit_ns + kNsPerS, graph.stop);
    info.sim_time_s = ns_to_s(clock.now_ns());
    info.runtime = "realtime";
    info.realtime_scheduling = rt->realtime_scheduling();
    runtime = std::move(rt);
  } else {
    static VirtualClock clock;
    auto ls = std::make_unique<LockstepRuntime>(clock, kNsPerMs);
    graph.add_to(*ls);
    const int64_t last = ls->run_until(limit_ns + kNsPerS, graph.stop);
    info.sim_time_s = ns_to_s(last);
    info.runtime = "lockstep";
    runtime = std::move(ls);
  }
  info.wall_time_s = ns_to_s(monotonic_now_ns() - wall0);
  const HoverScore& score = graph.score();
  info.success = score.landed && !score.crashed;
  info.failure_reason = info.success ? "" : (score.failure_reason.empty() ? "mission did not finish" : score.failure_reason);

  const nlohmann::ordered_json summary = make_summary(info, hover_metrics(score), *runtime,
                                              {{"imu_to_motor", &graph.imu_to_motor_ns}}, graph.channels());
  const std::string path = args.out_dir + "/summary.json";
  if (!write_json(path, summary)) return bad_input(path + ": cannot write");
  spdlog::info("{}: {} (pos_err_rms {:.4f} m, max {:.4f} m), sim {:.1f} s in {:.2f} s wall → {}", cfg.mission,
               info.success ? "success" : "FAILED: " + info.failure_reason, score.pos_err_rms(), score.max_err,
               info.sim_time_s, info.wall_time_s, path);
  return info.success ? kExitOk : kExitMissionFailed;
}

}  // namespace

int swiftlet_main(int argc, char** argv) {
  CLI::App app{"swiftlet — onboard autonomy executive for agile, vision-based quadrotors"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  SimArgs sim;
  CLI::App* sim_cmd = app.add_subcommand("sim", "fly a mission in the Simbody simulator");
  sim_cmd->add_option("mission", sim.mission, "mission name (config/missions/NAME.yaml)")->required();
  sim_cmd->add_option("--config", sim.config_file, "mission YAML to use instead of config/missions/MISSION.yaml");
  sim_cmd->add_option("--set", sim.sets, "override a parameter: key.path=value (validated like YAML)")
      ->allow_extra_args(false);
  sim_cmd->add_option("--seed", sim.seed, "random seed (same seed, bit-identical lockstep results)");
  sim_cmd->add_option("--out", sim.out_dir, "output directory for summary.json");
  sim_cmd->add_flag("--realtime", sim.realtime, "run the real-time runtime (SCHED_FIFO threads) instead of lockstep");
  sim_cmd->add_flag("--record", sim.record, "record DIR/log.mcap");
  sim_cmd->add_flag("--trace", sim.trace, "write DIR/trace.json (Chrome trace events)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "swiftlet: error: " << e.what() << "\n" << "run 'swiftlet --help' for usage\n";
    return kExitBadInput;
  }
  init_logging(log_level);
  int rc = kExitBadInput;
  try {
    if (sim_cmd->parsed()) rc = run_sim(sim);
  } catch (const std::exception& e) {
    // Start-up failures (a model that cannot be built from valid-looking parameters) end here.
    std::cerr << "swiftlet: error: " << e.what() << "\n";
    rc = kExitBadInput;
  }
  shutdown_logging();
  return rc;
}

}  // namespace swiftlet::tasks
