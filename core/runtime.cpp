// SPDX-License-Identifier: Apache-2.0
#include "core/runtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "core/clock.hpp"
#include "core/heap.hpp"
#include "core/msg/time.hpp"
#include "core/trace/tracer.hpp"

namespace swiftlet {

void RuntimeBase::add(Task& task) {
  const TaskSpec& spec = task.spec();
  if (const auto* p = std::get_if<Periodic>(&spec.trigger)) {
    if (p->period_ns <= 0 || p->period_ns % base_tick_ns_ != 0 || p->offset_ns < 0 ||
        p->offset_ns % base_tick_ns_ != 0) {
      throw std::invalid_argument("task '" + spec.name + "': period " + std::to_string(p->period_ns) +
                                  " ns and offset must be non-negative multiples of the base tick " +
                                  std::to_string(base_tick_ns_) + " ns");
    }
  }
  for (const Entry& e : entries_) {
    if (e.task->spec().name == spec.name) throw std::invalid_argument("task '" + spec.name + "' added twice");
  }
  Entry entry;
  entry.task = &task;
  const char* trap = std::getenv("SWIFTLET_HEAP_TRAP");  // wiring time: a debugging aid (core/heap.hpp)
  entry.heap_trap = trap != nullptr && spec.name == trap;
  // Stable insertion keeps add order among equal priorities.
  const auto pos = std::find_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) { return e.task->spec().priority < spec.priority; });
  entries_.insert(pos, entry);
  if (tracer_ != nullptr) attach_trace(task);
}

void RuntimeBase::attach_trace(Task& task) {
  const std::string& name = task.spec().name;
  const uint16_t track = tracer_->add_track(name);
  task.task_trace().attach(&tracer_->buffer(track), track, trace::intern(name));
}

void RuntimeBase::set_tracer(trace::Tracer* tracer) {
  if (tracer == tracer_) return;
  tracer_ = tracer;
  for (Entry& e : entries_) {
    if (tracer_ != nullptr) {
      attach_trace(*e.task);
    } else {
      e.task->task_trace().attach(nullptr, 0, 0);
    }
  }
}

const TaskStats* RuntimeBase::stats(const std::string& task_name) const {
  for (const Entry& e : entries_) {
    if (e.task->spec().name == task_name) return &e.stats;
  }
  return nullptr;
}

// Overruns are counted where each runtime judges them (lockstep: some only at the end of the
// tick), so the streak is brought up to date at the task's next run, one run late.
void RuntimeBase::update_overrun_streak(Entry& e) {
  TaskStats& st = e.stats;
  if (st.overruns == st.overruns_seen) {
    st.overrun_streak = 0;
    return;
  }
  st.overruns_seen = st.overruns;
  // The world's tasks and the file writers (TaskSpec::io) are not the flight graph's deadlines.
  if (++st.overrun_streak == static_cast<uint64_t>(storm_overruns_) && !e.task->spec().world && !e.task->spec().io) {
    ++st.deadline_storms;
    deadline_storms_.fetch_add(1, std::memory_order_relaxed);
  }
}

// Starved for storm_overruns() periods of at least 10 ms each (50 ms by default, whatever the
// task's rate): a fast task briefly delayed on a busy machine without SCHED_FIFO is not a storm.
void RuntimeBase::missed_in_a_row(Entry& e, uint64_t missed) {
  if (e.task->spec().world || e.task->spec().io || missed == 0) return;
  const auto* p = std::get_if<Periodic>(&e.task->spec().trigger);
  if (p == nullptr) return;
  constexpr int64_t kMinStarvedPeriodNs = 10'000'000;
  const int64_t starved_ns = static_cast<int64_t>(missed) * p->period_ns;
  if (starved_ns < storm_overruns_ * std::max(p->period_ns, kMinStarvedPeriodNs)) return;
  ++e.stats.deadline_storms;
  deadline_storms_.fetch_add(1, std::memory_order_relaxed);
}

int64_t RuntimeBase::execute(Entry& e, int64_t now_ns, int64_t wall_start_ns, int64_t lateness_ns) {
  if (e.has_run) update_overrun_streak(e);
  Tick tick{now_ns, e.has_run ? now_ns - e.last_run_ns : 0, e.stats.runs};
  trace::TaskTrace& tr = e.task->task_trace();
  if (tr.active()) tr.begin_slice(wall_start_ns, now_ns);
  if (!e.has_run) e.stats.first_run_ns = now_ns;
  const bool steady = now_ns - e.stats.first_run_ns >= TaskStats::kStartupNs;
  const uint64_t allocations_before = heap::thread_allocations();
  if (e.heap_trap && steady) heap::set_thread_trap(true);
  e.task->step(tick);
  if (e.heap_trap) heap::set_thread_trap(false);
  const uint64_t allocated = heap::thread_allocations() - allocations_before;
  const int64_t wall_end_ns = monotonic_now_ns();
  if (tr.active()) tr.end_slice(wall_end_ns);
  (steady ? e.stats.allocations : e.stats.startup_allocations) += allocated;
  e.stats.exec_ns.record(wall_end_ns - wall_start_ns);
  e.stats.lateness_ns.record(lateness_ns);
  ++e.stats.runs;
  e.last_run_ns = now_ns;
  e.has_run = true;
  return wall_end_ns;
}

// ---------------------------------------------------------------------------------------------
LockstepRuntime::LockstepRuntime(VirtualClock& clock, int64_t base_tick_ns)
    : RuntimeBase(base_tick_ns), clock_(clock), next_tick_ns_(clock.now_ns()) {}

// Execution time in lockstep is wall time around the step (a vDSO clock read, ~25 ns; the
// trace's slices use the same stamps). Wall time includes preemption by other processes on a
// shared machine, which is not the task's cost: a step over budget counts as an overrun only if
// it also used more CPU time than that budget. Thread CPU time is a system call (~0.2-1 µs here),
// so it is read around the steps that are costly or rare anyway — the simulated world's and those
// slower than the base tick — and the 1 kHz flight tasks are judged against what the tick's CPU
// time leaves after those. The world's time is also taken off the latency clock (clock.hpp).
int64_t LockstepRuntime::run_entry(Entry& e, int64_t t_ns) {
  const TaskSpec& spec = e.task->spec();
  const auto* p = std::get_if<Periodic>(&spec.trigger);
  const bool own_cpu = spec.world || p == nullptr || p->period_ns > base_tick_ns();
  const int64_t c0 = own_cpu ? thread_cpu_now_ns() : 0;
  const int64_t w0 = monotonic_now_ns();
  const int64_t w1 = execute(e, t_ns, w0, 0);
  const int64_t exec = w1 - w0;
  if (spec.world) exclude_from_latency_clock(exec);
  const int64_t budget = budget_of(spec);
  if (own_cpu) {
    const int64_t cpu = thread_cpu_now_ns() - c0;
    tick_measured_cpu_ns_ += cpu;
    if (budget > 0 && exec > budget && cpu > budget) ++e.stats.overruns;
    return 0;
  }
  return budget > 0 && exec > budget ? budget : 0;
}

int64_t LockstepRuntime::run_until(int64_t t_end_ns, const std::atomic<bool>& stop) {
  auto& entries = mutable_entries();
  int64_t last = next_tick_ns_ - base_tick_ns();
  // Bounded so that two on-data tasks feeding each other cannot spin forever within one tick.
  constexpr int kMaxOnDataRounds = 8;
  std::vector<std::pair<Entry*, int64_t>> over;  // (task, budget) of steps over budget in wall time
  over.reserve(entries.size() * (kMaxOnDataRounds + 1));
  while (next_tick_ns_ <= t_end_ns && !stop.load(std::memory_order_relaxed)) {
    const int64_t t = next_tick_ns_;
    clock_.set(t);
    over.clear();
    tick_measured_cpu_ns_ = 0;
    const int64_t cpu0 = thread_cpu_now_ns();
    auto run = [&](Entry& e) {
      if (const int64_t budget = run_entry(e, t)) over.emplace_back(&e, budget);
    };
    for (Entry& e : entries) {
      const auto* p = std::get_if<Periodic>(&e.task->spec().trigger);
      if (p != nullptr && t >= p->offset_ns && (t - p->offset_ns) % p->period_ns == 0) run(e);
    }
    for (int round = 0; round < kMaxOnDataRounds; ++round) {
      bool any = false;
      for (Entry& e : entries) {
        if (std::holds_alternative<OnData>(e.task->spec().trigger) && e.task->has_input()) {
          run(e);
          any = true;
        }
      }
      if (!any) break;
    }
    if (!over.empty()) {
      const int64_t tick_cpu = thread_cpu_now_ns() - cpu0 - tick_measured_cpu_ns_;
      for (auto& [e, budget] : over) {
        if (tick_cpu > budget) ++e->stats.overruns;
      }
    }
    last = t;
    next_tick_ns_ += base_tick_ns();
  }
  return last;
}

// ---------------------------------------------------------------------------------------------
RealtimeRuntime::RealtimeRuntime(MonotonicClock& clock, int64_t base_tick_ns)
    : RuntimeBase(base_tick_ns), clock_(clock) {}

void RealtimeRuntime::enter_realtime(const TaskSpec& spec) {
  pthread_setname_np(pthread_self(), spec.name.substr(0, 15).c_str());
  int cpu = spec.cpu, priority = spec.priority;
  if (const auto it = placements_.find(spec.name); it != placements_.end()) {  // read-only while threads run
    if (it->second.cpu >= 0) cpu = it->second.cpu;
    if (it->second.priority > 0) priority = it->second.priority;
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu) % CPU_SETSIZE, &set);
    pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  }
  sched_param sp{};
  sp.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0) {
    fifo_granted_.store(false);
    if (!warned_.exchange(true)) {
      spdlog::warn("real-time scheduling refused ({}): running with SCHED_OTHER; expect more jitter",
                   std::strerror(rc));
    }
  }
}

static timespec to_timespec(int64_t abs_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(abs_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(abs_ns % kNsPerS);
  return ts;
}

void RealtimeRuntime::run_periodic(Entry& e, int64_t start_abs_ns, int64_t end_abs_ns) {
  const auto& p = std::get<Periodic>(e.task->spec().trigger);
  const int64_t budget = budget_of(e.task->spec());
  int64_t release = start_abs_ns + p.offset_ns;
  const ReleaseFaults& f = release_faults_;
  const bool skipped_task = !f.skip_task.empty() && f.skip_task == e.task->spec().name;
  uint64_t jitter_state = 0x9e3779b97f4a7c15ULL ^ static_cast<uint64_t>(p.period_ns);  // xorshift, per thread
  uint64_t missed_run = 0;  // releases missed since the last run
  while (!done_.load(std::memory_order_relaxed) && release < end_abs_ns) {
    int64_t wake_at = release;
    const int64_t since_start = release - start_abs_ns;
    if (skipped_task && since_start >= f.skip_from_ns && since_start < f.skip_to_ns) {
      ++e.stats.missed;
      ++missed_run;
      release += p.period_ns;
      continue;
    }
    if (f.jitter_max_ns > 0 && since_start >= f.jitter_from_ns && since_start < f.jitter_to_ns) {
      jitter_state ^= jitter_state << 13;
      jitter_state ^= jitter_state >> 7;
      jitter_state ^= jitter_state << 17;
      wake_at += static_cast<int64_t>(jitter_state % static_cast<uint64_t>(f.jitter_max_ns + 1));
    }
    const timespec ts = to_timespec(wake_at);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const int64_t wake = monotonic_now_ns();
    missed_in_a_row(e, missed_run);
    const int64_t end = execute(e, wake - clock_.epoch_ns(), wake, wake - release);
    if (end - wake > budget) ++e.stats.overruns;
    release += p.period_ns;
    if (end > release) {  // skip releases that already passed rather than bursting
      const int64_t last = std::min(end, end_abs_ns);
      const int64_t behind = last > release ? (last - release) / p.period_ns + 1 : 0;
      e.stats.missed += static_cast<uint64_t>(behind);
      release += behind * p.period_ns;
      missed_run = static_cast<uint64_t>(behind);
    } else {
      missed_run = 0;
    }
  }
}

void RealtimeRuntime::run_on_data(Entry& e, int64_t end_abs_ns) {
  const int64_t budget = budget_of(e.task->spec());
  while (!done_.load(std::memory_order_relaxed) && monotonic_now_ns() < end_abs_ns) {
    const uint32_t seen = e.task->wakeup().generation();
    if (!e.task->has_input()) {
      // Checked after reading the generation: a stop notified before it is seen here, one
      // notified after it makes wait() return at once.
      if (done_.load(std::memory_order_acquire)) break;
      e.task->wakeup().wait(seen);
      continue;
    }
    const int64_t wake = monotonic_now_ns();
    const int64_t exec = execute(e, wake - clock_.epoch_ns(), wake, 0) - wake;
    if (budget > 0 && exec > budget) ++e.stats.overruns;
  }
}

namespace {

struct ThreadStart {
  RealtimeRuntime* runtime;
  void (*body)(RealtimeRuntime*, RuntimeBase::Entry*);
  RuntimeBase::Entry* entry;
};

void* thread_main(void* arg) {
  auto* start = static_cast<ThreadStart*>(arg);
  start->body(start->runtime, start->entry);
  return nullptr;
}

}  // namespace

void RealtimeRuntime::thread_body(RealtimeRuntime* self, Entry* e) {
  self->enter_realtime(e->task->spec());
  self->ready_.fetch_add(1, std::memory_order_release);
  // Wait for the release time set once every thread is up (and memory is locked).
  int64_t start = 0;
  while ((start = self->start_abs_ns_.load(std::memory_order_acquire)) == 0) {
    if (self->done_.load(std::memory_order_acquire)) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (std::holds_alternative<Periodic>(e->task->spec().trigger)) {
    self->run_periodic(*e, start, self->end_abs_ns_);
  } else {
    self->run_on_data(*e, self->end_abs_ns_);
  }
}

void RealtimeRuntime::run_for(int64_t duration_ns, const std::atomic<bool>& stop) {
  done_.store(false);
  ready_.store(0);
  start_abs_ns_.store(0);
  auto& entries = mutable_entries();
  // pthreads rather than std::thread: real-time threads get small, fixed stacks, so locking all
  // memory stays within RLIMIT_MEMLOCK and no 8 MB default stack is faulted in mid-flight.
  constexpr size_t kStackBytes = 512 * 1024;
  std::vector<ThreadStart> starts(entries.size());
  std::vector<pthread_t> threads;
  threads.reserve(entries.size());
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, kStackBytes);
  for (size_t i = 0; i < entries.size(); ++i) {
    starts[i] = ThreadStart{this, &RealtimeRuntime::thread_body, &entries[i]};
    pthread_t t{};
    const int rc = pthread_create(&t, &attr, &thread_main, &starts[i]);
    if (rc != 0) {
      done_.store(true, std::memory_order_release);
      for (pthread_t& started : threads) pthread_join(started, nullptr);
      pthread_attr_destroy(&attr);
      throw std::runtime_error("real-time runtime: cannot start thread for task '" + entries[i].task->spec().name +
                               "': " + std::strerror(rc));
    }
    threads.push_back(t);
  }
  pthread_attr_destroy(&attr);
  while (ready_.load(std::memory_order_acquire) < static_cast<int>(threads.size())) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  // Lock after the threads exist, so their stacks are locked as current pages.
  memory_locked_ = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!memory_locked_) spdlog::warn("mlockall failed ({}): pages may fault in flight", std::strerror(errno));
  // Release on a whole base tick shortly ahead, now that every thread is waiting.
  const int64_t base = base_tick_ns();
  const int64_t start = ((monotonic_now_ns() + 2 * kNsPerMs) / base + 1) * base;
  clock_.reset_epoch(start);
  if (on_release_) on_release_(start);
  end_abs_ns_ = start + duration_ns;
  start_abs_ns_.store(start, std::memory_order_release);
  // The supervising thread is not real-time: it only watches for the end or a stop request.
  while (monotonic_now_ns() < end_abs_ns_ && !stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  done_.store(true, std::memory_order_release);
  for (Entry& e : entries) e.task->wakeup().notify();
  for (pthread_t& t : threads) pthread_join(t, nullptr);
  if (memory_locked_) munlockall();
}

}  // namespace swiftlet
