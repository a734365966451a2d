// SPDX-License-Identifier: Apache-2.0
// The task model (DESIGN §3): a task is either periodic (period, offset, priority, optional CPU)
// or on-data (woken when one of its input channels has data). The same task object runs under
// the lockstep runtime (virtual time) and the real-time runtime (a SCHED_FIFO thread each).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "core/histogram.hpp"
#include "core/trace/name_table.hpp"
#include "core/trace/task_trace.hpp"
#include "core/wakeup.hpp"

namespace swiftlet {

struct Periodic {
  int64_t period_ns = 0;
  int64_t offset_ns = 0;  // release at offset + k * period
};
struct OnData {};

struct TaskSpec {
  std::string name;
  std::variant<Periodic, OnData> trigger;
  int priority = 0;        // higher runs first (lockstep) / SCHED_FIFO priority (real time)
  int cpu = -1;            // CPU affinity in the real-time runtime; -1 = any
  int64_t budget_ns = 0;   // execution-time budget; 0 = the period
  // Part of the simulated world (plant, sensor models, scorer), not of the flight graph: reported
  // apart (summary "sim_tasks"), and in lockstep its time is neither flight latency nor charged
  // to the flight tasks' overrun checks.
  bool world = false;
  // Writes files (the recorder, the trace writer): the lowest priority, off the real-time path,
  // its producers never wait on it. It encodes and writes through the heap by design — the one
  // exception to "no allocation after start-up" (core/heap.hpp), still counted in its stats.
  bool io = false;
};

// What a task sees of time. now_ns is the runtime clock (virtual or monotonic since start).
struct Tick {
  int64_t now_ns = 0;
  int64_t dt_ns = 0;   // since this task's previous run (0 on the first)
  uint64_t index = 0;  // how many times the task has run before
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskSpec& spec() const = 0;
  virtual void step(const Tick& tick) = 0;
  // On-data tasks: true when an input holds data. Called only from the task's own thread.
  virtual bool has_input() const { return false; }
  // On-data tasks: the Wakeup their input channels notify (set on the channels at wiring).
  Wakeup& wakeup() { return wakeup_; }
  // The runtime's handle on this task's trace track (RuntimeBase::set_tracer attaches it).
  trace::TaskTrace& task_trace() { return trace_; }

 protected:
  // Records a pipeline stage of sample `trace_id` inside the current execution's trace slice
  // (DESIGN §4). One predictable branch when no tracer is attached; no clock read, no allocation.
  void trace_stage(uint16_t stage_name_id, uint64_t trace_id) {
    if (trace_.active()) trace_.stage(stage_name_id, trace_id);
  }
  // Records one sample of a named value (a Chrome trace counter); the same cost as a stage.
  void trace_counter(uint16_t counter_name_id, double value) {
    if (trace_.active()) trace_.counter(counter_name_id, value);
  }
  // Drains `in` into `out`, keeping the newest message like Channel::pop_latest; the older ones
  // were consumed without effect, so their samples' flows end here at `superseded_stage`.
  template <class Ch, class Msg>
  bool pop_latest_traced(Ch& in, Msg& out, uint16_t superseded_stage) {
    bool any = false;
    Msg m;
    while (in.pop(m)) {
      if (any) trace_stage(superseded_stage, out.header.trace_id);
      out = m;
      any = true;
    }
    return any;
  }
  // Wiring time (constructors, member initializers): the id of a stage name.
  static uint16_t trace_name(std::string_view name) { return trace::intern(name); }

 private:
  Wakeup wakeup_;
  trace::TaskTrace trace_;
};

// Execution statistics the runtime keeps per task (never the task itself).
struct TaskStats {
  uint64_t runs = 0;
  uint64_t overruns = 0;    // execution time exceeded the budget (or period)
  uint64_t missed = 0;      // releases skipped because the previous run was still going
  uint64_t deadline_storms = 0;  // runs of RuntimeBase::storm_overruns() overruns in a row
  uint64_t overrun_streak = 0;   // overruns in a row so far
  uint64_t overruns_seen = 0;    // overruns when the streak was last updated
  // Heap allocations in the task's steps (core/heap.hpp; zero in builds without the malloc
  // hook): in its first kStartupNs of task time, and after — the steady state that must be zero.
  static constexpr int64_t kStartupNs = 1'000'000'000;
  uint64_t startup_allocations = 0;
  uint64_t allocations = 0;
  int64_t first_run_ns = 0;
  Histogram exec_ns;
  Histogram lateness_ns;    // release-to-start delay (always 0 in lockstep)
};

inline int64_t budget_of(const TaskSpec& spec) {
  if (spec.budget_ns > 0) return spec.budget_ns;
  if (const auto* p = std::get_if<Periodic>(&spec.trigger)) return p->period_ns;
  return 0;
}

}  // namespace swiftlet
