// SPDX-License-Identifier: Apache-2.0
// `swiftlet run --config config/onboard/FILE.yaml`: the flight graph on hardware. The autopilot's
// MAVLink link (UDP or serial) carries the IMU (HIGHRES_IMU) and pose (ODOMETRY) in and the body
// rate setpoints out (drivers/mavlink/px4_link_task.hpp); PX4 closes the rate loop; the mission
// waits for a ground command (or autostart) and PX4 armed in OFFBOARD (CommandedMission). Runs in
// the real-time runtime (SCHED_FIFO, mlockall, the file's CPU placement) until the mission is over,
// the time limit, or SIGINT/SIGTERM, then writes summary.json (+ log.mcap, trace.json).
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <spdlog/spdlog.h>

#include "core/clock.hpp"
#include "core/param_loader.hpp"
#include "core/recorder.hpp"
#include "core/runtime.hpp"
#include "drivers/camera/opencv_frame_source.hpp"
#include "drivers/channel_drivers.hpp"
#include "drivers/events/event_file.hpp"
#include "drivers/events/file_event_source.hpp"
#include "drivers/io/byte_links.hpp"
#include "drivers/mavlink/px4_link_task.hpp"
#include "drivers/rangefinder/serial_range_source.hpp"
#include "drivers/servo/serial_servo_sink.hpp"
#include "tasks/cli/commands.hpp"
#include "tasks/cli/onboard_config.hpp"
#include "tasks/cli/run_outputs.hpp"
#include "tasks/cli/summary.hpp"
#include "tasks/flight_graph.hpp"
#include "tasks/event_source_task.hpp"
#include "tasks/recorder_task.hpp"

namespace swiftlet::cli {

namespace {

std::atomic<bool> g_signalled{false};
extern "C" void on_signal(int) { g_signalled.store(true); }

// 50 Hz, lowest priority: ends the run a little after the mission is over (so the disarm command
// goes out), or at once on a signal.
class RunMonitorTask final : public Task {
 public:
  RunMonitorTask(Channel<msg::MissionStatus>& status, std::atomic<bool>& stop) : status_(status), stop_(stop) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    msg::MissionStatus s;
    while (status_.pop(s)) {
      last_mode_ = s.mode;
      if (s.done && done_at_ns_ < 0) done_at_ns_ = tick.now_ns;
    }
    if (g_signalled.load() || (done_at_ns_ >= 0 && tick.now_ns - done_at_ns_ > kGrace)) stop_.store(true);
  }
  msg::MissionMode last_mode() const { return last_mode_; }
  bool mission_over() const { return done_at_ns_ >= 0; }

 private:
  static constexpr int64_t kGrace = 2 * kNsPerS;
  TaskSpec spec_{.name = "run_monitor", .trigger = Periodic{20 * kNsPerMs, 0}, .priority = 5};
  Channel<msg::MissionStatus>& status_;
  std::atomic<bool>& stop_;
  msg::MissionMode last_mode_ = msg::MissionMode::Idle;
  int64_t done_at_ns_ = -1;
};

std::unique_ptr<drivers::ByteLink> open_link(const LinkParams& p, std::string& error) {
  if (p.transport == LinkParams::Transport::Udp) {
    auto link = std::make_unique<drivers::UdpLink>();
    if (!link->open(p.udp, error)) return nullptr;
    return link;
  }
  if (p.transport == LinkParams::Transport::Serial) {
    auto link = std::make_unique<drivers::SerialLink>();
    if (!link->open(p.serial, error)) return nullptr;
    return link;
  }
  return nullptr;
}

// The signing key: 64 hex digits in key_file (relative to the onboard file), or a passphrase.
bool signing_key(const SigningParams& p, const std::string& onboard_file, std::optional<drivers::mavlink::SigningKey>& key,
                 std::string& error) {
  if (!p.passphrase.empty()) {
    key = drivers::mavlink::key_from_passphrase(p.passphrase);
    return true;
  }
  if (p.key_file.empty()) return true;
  std::filesystem::path path(p.key_file);
  if (path.is_relative()) path = std::filesystem::path(onboard_file).parent_path() / path;
  std::ifstream in(path);
  std::string hex;
  if (!in || !(in >> hex)) {
    error = path.string() + ": cannot read the signing key (onboard.signing.key_file)";
    return false;
  }
  if (hex.size() != 64 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    error = path.string() + ": expected the 32-byte signing key as 64 hex digits";
    return false;
  }
  drivers::mavlink::SigningKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  key = k;
  return true;
}

nlohmann::ordered_json parser_json(const drivers::mavlink::Parser::Stats& s) {
  return {{"frames", s.frames},
          {"bad_crc", s.bad_crc},
          {"unknown_msgid", s.unknown_msgid},
          {"unsigned_rejected", s.unsigned_rejected},
          {"bad_signature", s.bad_signature},
          {"replayed", s.replayed},
          {"bytes_skipped", s.bytes_skipped}};
}

}  // namespace

int run_onboard(const RunArgs& args) {
  OnboardConfig cfg;
  std::vector<std::string> errors;
  if (!load_onboard_config(config_dir(), args.config_file, args.sets, cfg, errors)) {
    for (const auto& e : errors) std::cerr << "swiftlet: error: " << e << "\n";
    return kExitBadInput;
  }
  const OnboardParams& ob = cfg.onboard;
  std::optional<drivers::mavlink::SigningKey> key;
  std::string err;
  if (!signing_key(ob.signing, cfg.file, key, err)) return bad_input(err);
  if (!prepare_run_dir(args.out_dir, "", err)) return bad_input(err);
  {
    std::ofstream params(args.out_dir + "/params.txt");
    for (const auto& line : print_params(cfg)) params << line << "\n";
    for (const auto& line : print_params(cfg.flight.vehicle)) params << "vehicle." << line << "\n";
  }

  std::unique_ptr<drivers::ByteLink> autopilot = open_link(ob.autopilot, err);
  if (!autopilot) return bad_input(cfg.file + ": onboard.autopilot: " + err);
  std::unique_ptr<drivers::ByteLink> ground;
  if (ob.ground.transport != LinkParams::Transport::None) {
    ground = open_link(ob.ground, err);
    if (!ground) return bad_input(cfg.file + ": onboard.ground: " + err);
  }

  RunOutputs outputs;
  if (!outputs.open(args.out_dir, args.record, args.trace, err)) return bad_input(err);
  Recorder* recorder = outputs.recorder();

  // The link task's channels: it feeds the flight graph's sources and takes the rate loop's
  // setpoints; the mission hears the autopilot and the ground station through it.
  ChannelSet channels;
  auto& imu_ch = channels.make<msg::ImuSample>("px4_link->sensor_io.imu", 64);
  auto& pose_ch = channels.make<msg::PoseMeasurement>("px4_link->sensor_io.pose", 16);
  auto& setpoint_ch = channels.make<msg::RateThrustCommand>("rate_loop->px4_link", 16);
  auto& autopilot_ch = channels.make<msg::AutopilotStatus>("px4_link->mission.autopilot", 16);
  auto& commands_ch = channels.make<msg::GroundCommand>("px4_link->mission.commands", 16);
  auto& results_ch = channels.make<msg::GroundCommandResult>("mission->px4_link.results", 16);
  auto& status_ch = channels.make<msg::MissionStatus>("mission->run_monitor", 16);
  drivers::ChannelImuSource imu_source(imu_ch);
  drivers::ChannelPoseSource pose_source(pose_ch);
  drivers::ChannelRateCommandSink setpoints(setpoint_ch);

  // The drivers the mission needs (the flight graph says which it lacks).
  MonotonicClock clock;
  std::unique_ptr<FramePool> frames;
  std::unique_ptr<drivers::camera::OpenCvFrameSource> camera;
  std::unique_ptr<drivers::rangefinder::SerialRangeSource> range;
  std::unique_ptr<drivers::servo::SerialServoSink> servos;
  if (ob.camera.enabled) {
    const msg::CameraDescription& cam = cfg.flight.frames_camera();
    frames = std::make_unique<FramePool>(cam.width_px, cam.height_px);
    camera = std::make_unique<drivers::camera::OpenCvFrameSource>(ob.camera.params, *frames, clock);
    if (!camera->open(err)) return bad_input(cfg.file + ": onboard.camera: " + err);
  }
  if (ob.rangefinder.enabled) {
    range = std::make_unique<drivers::rangefinder::SerialRangeSource>(ob.rangefinder.params, clock);
    if (!range->open(err)) return bad_input(cfg.file + ": onboard.rangefinder: " + err);
  }
  if (ob.servos.enabled) {
    servos = std::make_unique<drivers::servo::SerialServoSink>(ob.servos.params, clock);
    if (!servos->open(err)) return bad_input(cfg.file + ": onboard.servos: " + err);
  }
  drivers::events::EventFile event_file;
  std::unique_ptr<drivers::events::FileEventSource> event_source;
  std::unique_ptr<tasks::EventSourceTask> event_task;
  Channel<msg::EventPacket>* events_ch = nullptr;
  if (ob.events.enabled) {
    events_ch = &channels.make<msg::EventPacket>("event_source->event_detector", 32);
    std::filesystem::path path(ob.events.params.file);
    if (path.is_relative()) path = std::filesystem::path(cfg.file).parent_path() / path;
    if (!event_file.open(path.string())) return bad_input(cfg.file + ": onboard.events: " + path.string() + ": " + std::string(event_file.error().message()));
    event_source = std::make_unique<drivers::events::FileEventSource>(event_file, clock);
    event_task = std::make_unique<tasks::EventSourceTask>(*event_source, *events_ch);
  }

  tasks::FlightGraph::Bindings bindings{imu_source, pose_source, nullptr, &setpoints};
  bindings.frames = frames.get();
  bindings.range = range.get();
  bindings.servos = servos.get();
  bindings.event_packets[0] = events_ch;
  bindings.status_observer = &status_ch;
  bindings.command_gate = &ob.commands;
  bindings.autopilot_status = &autopilot_ch;
  bindings.ground_commands = ground ? &commands_ch : nullptr;
  bindings.command_results = ground ? &results_ch : nullptr;
  std::unique_ptr<tasks::FlightGraph> flight;
  try {
    flight = std::make_unique<tasks::FlightGraph>(cfg.flight, bindings, recorder);
  } catch (const std::exception& e) {
    return bad_input(cfg.file + ": " + e.what() + " (onboard.camera / rangefinder / servos / events: enabled)");
  }
  drivers::mavlink::Px4LinkParams link_params;
  link_params.px4 = ob.px4;
  link_params.autostart = ob.commands.autostart;
  link_params.ground_link_id = static_cast<uint8_t>(ob.signing.link_id);
  drivers::mavlink::Px4LinkTask link_task(
      link_params, *autopilot, ground.get(), key,
      {imu_ch, &pose_ch, setpoint_ch, &autopilot_ch, ground ? &commands_ch : nullptr, ground ? &results_ch : nullptr});
  std::atomic<bool> stop{false};
  RunMonitorTask monitor(status_ch, stop);
  std::unique_ptr<tasks::RecorderTask> recorder_task;
  if (recorder != nullptr) {
    outputs.write_config(tasks::flight_config_to_json(cfg.flight));  // `swiftlet replay` of an onboard log
    recorder_task = std::make_unique<tasks::RecorderTask>(*recorder);
  }

  RealtimeRuntime runtime(clock, kNsPerMs);
  runtime.on_release([&outputs](int64_t epoch_ns) { outputs.write_clock(epoch_ns); });
  flight->add_to(runtime);
  runtime.add(link_task);
  if (event_task) runtime.add(*event_task);
  runtime.add(monitor);
  if (recorder_task) runtime.add(*recorder_task);
  outputs.attach(runtime);
  const RealtimeParams& rt = ob.realtime;
  for (const auto& [task, cpu] : {std::pair{"px4_link", rt.px4_link_cpu}, {"sensor_io", rt.sensor_io_cpu},
                                   {"rate_loop", rt.rate_loop_cpu}, {"ekf", rt.ekf_cpu}, {"controller", rt.controller_cpu},
                                   {"mpc", rt.controller_cpu}, {"mission", rt.mission_cpu}, {"tag_detector", rt.detector_cpu},
                                   {"gap_detector", rt.detector_cpu}, {"event_detector", rt.detector_cpu}}) {
    if (cpu >= 0) runtime.place(task, {.cpu = cpu});
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  spdlog::info("run {} vehicle {} over {} ({}{})", cfg.flight.mission, cfg.flight.vehicle.name,
               ob.autopilot.transport == LinkParams::Transport::Udp ? "UDP" : "serial",
               ground ? (key ? "signed ground commands" : "unsigned ground commands") : "no ground link",
               ob.commands.autostart ? ", autostart" : "");
  const int64_t wall0 = monotonic_now_ns();
  const int64_t limit = ob.duration_s > 0.0 ? s_to_ns(ob.duration_s) : 365LL * 24 * 3600 * kNsPerS;
  if (camera) camera->start();
  if (servos) servos->start();
  runtime.run_for(limit, stop);
  if (camera) camera->stop();
  if (servos) servos->stop();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  const drivers::mavlink::Px4Offboard& px4 = link_task.offboard();
  const auto& st = px4.stats();
  const mission::CommandedMission& mission_logic = *flight->commanded();
  RunInfo info;
  info.mission = cfg.flight.mission;
  info.runtime = "realtime";
  info.realtime_scheduling = runtime.realtime_scheduling();
  info.sim_time_s = ns_to_s(clock.now_ns());
  info.wall_time_s = ns_to_s(monotonic_now_ns() - wall0);
  const bool failsafe = mission_logic.phase() == mission::CommandedMission::Phase::Failsafe;
  using Px4State = drivers::mavlink::Px4Offboard::State;
  const bool never_linked = px4.state() == Px4State::WaitingForAutopilot;
  info.success = !failsafe && !never_linked && px4.state() != Px4State::Failed;
  info.failure_reason = failsafe       ? "the autopilot took over (" + std::string(to_string(px4.state())) + ")"
                        : never_linked ? "no heartbeat from the autopilot"
                        : px4.state() == Px4State::Failed ? "PX4 refused or left OFFBOARD"
                                                          : "";
  nlohmann::ordered_json metrics = {{"phase", to_string(mission_logic.phase())},
                                    {"mode", msg::to_string(monitor.last_mode())},
                                    {"mission_over", monitor.mission_over()},
                                    {"stopped_by_signal", g_signalled.load()}};

  std::vector<const ChannelBase*> all = flight->channels();
  for (const auto* c : channels.list()) all.push_back(c);
  outputs.close(all);
  const auto latencies = flight->latencies();
  auto summary = make_summary(info, metrics, runtime, latencies, all);
  add_flight_blocks(*flight, summary);
  if (event_task) {
    const auto& es = event_task->stats();
    summary["event_source"] = {{"file", ob.events.params.file}, {"packets", es.packets}, {"events", es.events},
                               {"packets_dropped", es.packets_dropped}, {"events_dropped", es.events_dropped}};
  }
  summary["px4"] = {{"state", to_string(px4.state())},
                    {"clock_synced", px4.clock_synced()},
                    {"clock_offset_ns", px4.clock_offset_ns()},
                    {"heartbeats_sent", st.heartbeats_sent},
                    {"setpoints_sent", st.setpoints_sent},
                    {"setpoints_withheld", st.setpoints_withheld},
                    {"commands_sent", st.commands_sent},
                    {"command_retries", st.command_retries},
                    {"acks_accepted", st.acks_accepted},
                    {"acks_denied", st.acks_denied},
                    {"link_losses", st.link_losses},
                    {"imu_samples", st.imu_samples},
                    {"imu_dropped", st.imu_dropped},
                    {"poses", st.poses},
                    {"poses_dropped", st.poses_dropped},
                    {"poses_rejected", st.poses_rejected},
                    {"timesync_replies", st.timesync_replies},
                    {"frames_unsent", link_task.stats().frames_unsent},
                    {"parser", parser_json(link_task.autopilot_parser())},
                    {"link", {{"bytes_in", autopilot->stats().bytes_in}, {"bytes_out", autopilot->stats().bytes_out},
                              {"write_errors", autopilot->stats().write_errors}}}};
  if (ground) {
    const auto& gs = link_task.stats();
    summary["ground"] = {{"signed", key.has_value()},
                         {"commands", gs.ground_commands},
                         {"unknown_commands", gs.ground_unknown},
                         {"not_for_us", gs.ground_not_for_us},
                         {"acks_sent", gs.acks_sent},
                         {"parser", parser_json(link_task.ground_parser())}};
  }
  if (const nlohmann::json trace = outputs.trace_summary(); !trace.is_null()) summary["trace"] = trace;
  const std::string path = args.out_dir + "/summary.json";
  if (!write_json(path, summary) || !write_json(args.out_dir + "/histograms.json", make_histograms(runtime, latencies))) {
    return bad_input(path + ": cannot write");
  }
  spdlog::info("run {}: {} (PX4 {}), {:.1f} s → {}", cfg.flight.mission,
               info.success ? "ok" : "FAILED: " + info.failure_reason, to_string(px4.state()), info.wall_time_s, path);
  return info.success ? kExitOk : kExitMissionFailed;
}

}  // namespace swiftlet::cli
