// SPDX-License-Identifier: Apache-2.0
// trace_writer, periodic (default 100 ms), lowest priority: drains the tracer's rings into the
// Chrome trace file so they never fill in a long run. Not real-time work (JSON formatting, file
// I/O), hence the lowest priority; the final drain is ChromeTraceWriter::close() after the run.
#pragma once
#include <cstdint>

#include "core/task.hpp"
#include "core/msg/time.hpp"
#include "core/trace/chrome_trace_writer.hpp"

namespace swiftlet::trace {

class TraceWriterTask final : public Task {
 public:
  explicit TraceWriterTask(ChromeTraceWriter& writer, int64_t period_ns = 100 * kNsPerMs)
      : spec_{.name = "trace_writer", .trigger = Periodic{period_ns, 0}, .priority = 1, .io = true}, writer_(writer) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& /*tick*/) override { writer_.drain(); }

 private:
  TaskSpec spec_;
  ChromeTraceWriter& writer_;
};

}  // namespace swiftlet::trace
