// SPDX-License-Identifier: Apache-2.0
// What both runtimes share: the task table, wiring checks and per-task statistics. Tasks are
// ordered by priority (higher first), then by the order they were added; that order is the
// lockstep execution order and so part of the determinism contract.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/task.hpp"

namespace swiftlet {

namespace trace {
class Tracer;
}

class RuntimeBase {
 public:
  struct Entry {
    Task* task = nullptr;
    TaskStats stats;
    int64_t last_run_ns = 0;
    bool has_run = false;
    bool heap_trap = false;  // named by SWIFTLET_HEAP_TRAP (core/heap.hpp)
  };

  explicit RuntimeBase(int64_t base_tick_ns) : base_tick_ns_(base_tick_ns) {}
  virtual ~RuntimeBase() = default;

  // Wiring-time check: periods must be positive multiples of the base tick. Throws
  // std::invalid_argument (start-up only).
  void add(Task& task);
  const std::vector<Entry>& entries() const { return entries_; }
  const TaskStats* stats(const std::string& task_name) const;
  int64_t base_tick_ns() const { return base_tick_ns_; }
  // Wiring time, not while running: with a tracer every task execution is recorded as a slice
  // on the task's own track (added to the tracer now for the tasks already added, at add() for
  // later ones); nullptr detaches. Without a tracer the runtimes take no extra timestamps.
  void set_tracer(trace::Tracer* tracer);
  trace::Tracer* tracer() const { return tracer_; }
  // Deadline storms (issue 12): a flight task (not the simulated world's, not a file writer)
  // overrunning its budget storm_overruns() runs in a row, or starved of releases as long
  // (missed_in_a_row), is a storm, counted per task (TaskStats::deadline_storms) and here, for
  // all tasks, as an atomic a flight task may poll (the mission's failsafe does).
  void set_storm_overruns(int n) { storm_overruns_ = std::max(1, n); }
  int storm_overruns() const { return storm_overruns_; }
  const std::atomic<uint64_t>& deadline_storms() const { return deadline_storms_; }

 protected:
  std::vector<Entry>& mutable_entries() { return entries_; }
  // One step of a task at its time now_ns, started at wall time wall_start_ns (the trace slice
  // begins there), with its lateness: the statistics and trace slice every runtime keeps.
  // Returns the wall time at the step's end.
  int64_t execute(Entry& e, int64_t now_ns, int64_t wall_start_ns, int64_t lateness_ns);
  // A flight task starved of storm_overruns() periods in a row (of at least 10 ms each: the
  // real-time runtime's skipped releases) is in a deadline storm too.
  void missed_in_a_row(Entry& e, uint64_t missed);

 private:
  void attach_trace(Task& task);
  int64_t base_tick_ns_;
  std::vector<Entry> entries_;
  trace::Tracer* tracer_ = nullptr;
  int storm_overruns_ = 5;
  std::atomic<uint64_t> deadline_storms_{0};

  void update_overrun_streak(Entry& e);
};

// Deterministic virtual-time runtime (simulation, replay, tests). At every base tick the due
// periodic tasks run in priority order, then on-data tasks whose inputs hold data. Execution
// time is wall time around the step; overruns are confirmed against the tick's CPU time;
// lateness is zero by construction. Trace slices are wall
// time (read only when a tracer is attached) around the CPU-time measurement.
class LockstepRuntime final : public RuntimeBase {
 public:
  LockstepRuntime(class VirtualClock& clock, int64_t base_tick_ns);
  // Runs ticks t = now, now + base, ... up to t_end_ns, or until `stop` becomes true (checked
  // after every tick). Returns the time of the last tick run.
  int64_t run_until(int64_t t_end_ns, const std::atomic<bool>& stop);

 private:
  // Runs one step; returns its budget if the step took longer than that in wall time, else 0.
  int64_t run_entry(Entry& e, int64_t t_ns);
  VirtualClock& clock_;
  int64_t next_tick_ns_ = 0;
  int64_t tick_measured_cpu_ns_ = 0;  // CPU time of the steps measured on their own, this tick
};

// Thread-per-task runtime: SCHED_FIFO at each task's priority, mlockall, CPU affinity and
// clock_nanosleep(TIMER_ABSTIME). Without permission for real-time scheduling it logs one
// warning and runs with SCHED_OTHER; overruns and missed releases are counted, never hidden.
class RealtimeRuntime final : public RuntimeBase {
 public:
  RealtimeRuntime(class MonotonicClock& clock, int64_t base_tick_ns);
  // Where a task's thread runs, overriding its TaskSpec (an onboard file's `realtime.tasks`):
  // cpu -1 and priority 0 keep the spec's. Before run_for.
  struct Placement {
    int cpu = -1;
    int priority = 0;
  };
  void place(const std::string& task_name, Placement placement) { placements_[task_name] = placement; }
  // Injected scheduling faults (issue 12, `fault.clock_jitter` / `fault.missed_releases` of the
  // sim), in ns after the run's start: between jitter_from and jitter_to every periodic task's
  // release is late by a uniform [0, jitter_max_ns] more; between skip_from and skip_to every
  // release of task `skip_task` is missed (counted in its `missed`) as if it were starved.
  struct ReleaseFaults {
    int64_t jitter_from_ns = 0, jitter_to_ns = 0, jitter_max_ns = 0;
    std::string skip_task;
    int64_t skip_from_ns = 0, skip_to_ns = 0;
  };
  void set_release_faults(ReleaseFaults faults) { release_faults_ = std::move(faults); }
  // Called on the supervising thread with the release time (CLOCK_MONOTONIC ns, the epoch of the
  // runtime clock) just before the task threads are let go: e.g. to record it in the log, which
  // ties the log's times to the machine's clock. Before run_for.
  void on_release(std::function<void(int64_t epoch_ns)> callback) { on_release_ = std::move(callback); }
  // Runs every task on its own thread for duration_ns or until `stop` becomes true.
  void run_for(int64_t duration_ns, const std::atomic<bool>& stop);
  bool realtime_scheduling() const { return fifo_granted_.load(); }
  bool memory_locked() const { return memory_locked_; }

 private:
  void run_periodic(Entry& e, int64_t start_abs_ns, int64_t end_abs_ns);
  void run_on_data(Entry& e, int64_t end_abs_ns);
  void enter_realtime(const TaskSpec& spec);
  std::map<std::string, Placement> placements_;
  ReleaseFaults release_faults_;  // read-only while threads run
  std::function<void(int64_t)> on_release_;
  static void thread_body(RealtimeRuntime* self, Entry* e);
  MonotonicClock& clock_;
  std::atomic<int> ready_{0};
  std::atomic<int64_t> start_abs_ns_{0};
  int64_t end_abs_ns_ = 0;
  std::atomic<bool> done_{false};
  std::atomic<bool> fifo_granted_{true};
  std::atomic<bool> warned_{false};
  bool memory_locked_ = false;
};

}  // namespace swiftlet
