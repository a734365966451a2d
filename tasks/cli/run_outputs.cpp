// SPDX-License-Identifier: Apache-2.0
#include "tasks/cli/run_outputs.hpp"

#include <spdlog/spdlog.h>

#include "tasks/flow_stages.hpp"

namespace swiftlet::cli {

bool RunOutputs::open(const std::string& dir, bool record, bool trace, std::string& error) {
  dir_ = dir;
  if (record) {
    recorder_ = std::make_unique<Recorder>();
    if (!recorder_->open(dir + "/log.mcap", error)) return false;
  }
  if (trace) {
    tracer_ = std::make_unique<trace::Tracer>();
    for (std::string_view stage : tasks::kFlowEnds) tracer_->add_terminal_stage(trace::intern(stage));
    trace_writer_ = std::make_unique<trace::ChromeTraceWriter>(*tracer_);
    if (!trace_writer_->open(dir + "/trace.json")) {
      error = dir + "/trace.json: cannot write";
      return false;
    }
    trace_task_ = std::make_unique<trace::TraceWriterTask>(*trace_writer_);
  }
  return true;
}

void RunOutputs::write_config(const nlohmann::json& config) {
  if (recorder_) recorder_->write_now("/config", "swiftlet.RunConfig", R"({"type":"object","title":"RunConfig"})", 0, config.dump());
}

void RunOutputs::write_clock(int64_t monotonic_epoch_ns) {
  if (!recorder_) return;
  const nlohmann::json clock = {{"monotonic_epoch_ns", monotonic_epoch_ns}};
  recorder_->write_now("/clock", "swiftlet.Clock", R"({"type":"object","title":"Clock"})", 0, clock.dump());
}

void RunOutputs::attach(RuntimeBase& runtime) {
  if (!tracer_) return;
  runtime.add(*trace_task_);
  runtime.set_tracer(tracer_.get());
}

void RunOutputs::close(std::vector<const ChannelBase*>& channels) {
  if (recorder_) {
    std::string err;
    if (!recorder_->close(err)) spdlog::error("recording incomplete: {}", err);
    for (const auto* c : recorder_->channels()) channels.push_back(c);
  }
  if (trace_writer_ && !trace_writer_->close()) spdlog::error("{}/trace.json: incomplete", dir_);
}

nlohmann::json RunOutputs::trace_summary() const {
  if (!tracer_) return nullptr;
  return {{"events", trace_writer_->events_written()}, {"dropped", tracer_->dropped_total()}};
}

}  // namespace swiftlet::cli
