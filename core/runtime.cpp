// SPDX-License-Identifier: Apache-2.0
#include "core/runtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "core/clock.hpp"
#include "core/time.hpp"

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
  // Stable insertion keeps add order among equal priorities.
  const auto pos = std::find_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) { return e.task->spec().priority < spec.priority; });
  entries_.insert(pos, entry);
}

const TaskStats* RuntimeBase::stats(const std::string& task_name) const {
  for (const Entry& e : entries_) {
    if (e.task->spec().name == task_name) return &e.stats;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
LockstepRuntime::LockstepRuntime(VirtualClock& clock, int64_t base_tick_ns)
    : RuntimeBase(base_tick_ns), clock_(clock), next_tick_ns_(clock.now_ns()) {}

void LockstepRuntime::run_entry(Entry& e, int64_t t_ns) {
  Tick tick{t_ns, e.has_run ? t_ns - e.last_run_ns : 0, e.stats.runs};
  // Lockstep measures the step's CPU time: on a shared machine, being preempted by another
  // process is not the task's cost and must not count as an overrun.
  const int64_t c0 = thread_cpu_now_ns();
  e.task->step(tick);
  const int64_t exec = thread_cpu_now_ns() - c0;
  e.stats.exec_ns.record(exec);
  e.stats.lateness_ns.record(0);
  const int64_t budget = budget_of(e.task->spec());
  if (budget > 0 && exec > budget) ++e.stats.overruns;
  ++e.stats.runs;
  e.last_run_ns = t_ns;
  e.has_run = true;
}

int64_t LockstepRuntime::run_until(int64_t t_end_ns, const std::atomic<bool>& stop) {
  auto& entries = mutable_entries();
  int64_t last = next_tick_ns_ - base_tick_ns();
  // Bounded so that two on-data tasks feeding each other cannot spin forever within one tick.
  constexpr int kMaxOnDataRounds = 8;
  while (next_tick_ns_ <= t_end_ns && !stop.load(std::memory_order_relaxed)) {
    const int64_t t = next_tick_ns_;
    clock_.set(t);
    for (Entry& e : entries) {
      const auto* p = std::get_if<Periodic>(&e.task->spec().trigger);
      if (p != nullptr && t >= p->offset_ns && (t - p->offset_ns) % p->period_ns == 0) run_entry(e, t);
    }
    for (int round = 0; round < kMaxOnDataRounds; ++round) {
      bool any = false;
      for (Entry& e : entries) {
        if (std::holds_alternative<OnData>(e.task->spec().trigger) && e.task->has_input()) {
          run_entry(e, t);
          any = true;
        }
      }
      if (!any) break;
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
  if (spec.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(spec.cpu) % CPU_SETSIZE, &set);
    pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  }
  sched_param sp{};
  sp.sched_priority = std::clamp(spec.priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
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
  while (!done_.load(std::memory_order_relaxed) && release < end_abs_ns) {
    const timespec ts = to_timespec(release);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const int64_t wake = monotonic_now_ns();
    const int64_t now = wake - clock_.epoch_ns();
    Tick tick{now, e.has_run ? now - e.last_run_ns : 0, e.stats.runs};
    e.task->step(tick);
    const int64_t end = monotonic_now_ns();
    e.stats.lateness_ns.record(wake - release);
    e.stats.exec_ns.record(end - wake);
    if (end - wake > budget) ++e.stats.overruns;
    ++e.stats.runs;
    e.last_run_ns = now;
    e.has_run = true;
    release += p.period_ns;
    if (end > release) {  // skip releases that already passed rather than bursting
      const int64_t behind = (end - release) / p.period_ns + 1;
      e.stats.missed += static_cast<uint64_t>(behind);
      release += behind * p.period_ns;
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
    const int64_t now = wake - clock_.epoch_ns();
    Tick tick{now, e.has_run ? now - e.last_run_ns : 0, e.stats.runs};
    e.task->step(tick);
    const int64_t exec = monotonic_now_ns() - wake;
    e.stats.exec_ns.record(exec);
    e.stats.lateness_ns.record(0);
    if (budget > 0 && exec > budget) ++e.stats.overruns;
    ++e.stats.runs;
    e.last_run_ns = now;
    e.has_run = true;
  }
}

void RealtimeRuntime::run_for(int64_t duration_ns, const std::atomic<bool>& stop) {
  memory_locked_ = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!memory_locked_) spdlog::warn("mlockall failed ({}): pages may fault in flight", std::strerror(errno));
  done_.store(false);
  // Start on a whole base tick a little in the future so every thread is up before release.
  const int64_t base = base_tick_ns();
  const int64_t start = ((monotonic_now_ns() + 20 * kNsPerMs) / base + 1) * base;
  clock_.reset_epoch(start);
  const int64_t end = start + duration_ns;
  std::vector<std::thread> threads;
  threads.reserve(mutable_entries().size());
  for (Entry& e : mutable_entries()) {
    threads.emplace_back([this, &e, start, end] {
      enter_realtime(e.task->spec());
      if (std::holds_alternative<Periodic>(e.task->spec().trigger)) {
        run_periodic(e, start, end);
      } else {
        run_on_data(e, end);
      }
    });
  }
  // The supervising thread is not real-time: it only watches for the end or a stop request.
  while (monotonic_now_ns() < end && !stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  done_.store(true, std::memory_order_release);
  for (Entry& e : mutable_entries()) e.task->wakeup().notify();
  for (std::thread& t : threads) t.join();
  if (memory_locked_) munlockall();
}

}  // namespace swiftlet
