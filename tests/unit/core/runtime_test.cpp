// SPDX-License-Identifier: Apache-2.0
// Runtimes (DESIGN §3): lockstep release times, priority order within a tick, on-data tasks in
// the producer's tick, the stop flag, wiring checks and determinism; the real-time runtime's run
// counts, statistics and stop, with or without SCHED_FIFO (whichever this machine grants).
#include "core/runtime.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "core/channel.hpp"
#include "core/clock.hpp"
#include "core/msg/header.hpp"
#include "core/msg/time.hpp"

namespace swiftlet {
namespace {

constexpr int64_t kBaseNs = kNsPerMs;

struct LogEntry {
  std::string task;
  int64_t now_ns;
  int64_t dt_ns;
  uint64_t index;
  bool operator==(const LogEntry&) const = default;
};
using Log = std::vector<LogEntry>;

// A task that appends every run to a shared log and then calls an optional hook.
class LoggingTask : public Task {
 public:
  LoggingTask(TaskSpec spec, Log& log, std::function<void(const Tick&)> hook = {})
      : spec_(std::move(spec)), log_(log), hook_(std::move(hook)) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    log_.push_back({spec_.name, tick.now_ns, tick.dt_ns, tick.index});
    ++runs_;
    if (hook_) hook_(tick);
  }
  int runs() const { return runs_; }

 private:
  TaskSpec spec_;
  Log& log_;
  std::function<void(const Tick&)> hook_;
  int runs_ = 0;
};

// On-data consumer: drains its channel each run and remembers what it got.
class ConsumerTask : public Task {
 public:
  ConsumerTask(std::string name, Channel<msg::Header>& in, Log* log, int priority = 0)
      : spec_{std::move(name), OnData{}, priority, -1, 0}, in_(in), log_(log) {
    in_.set_wakeup(&wakeup());
  }
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !in_.empty(); }
  void step(const Tick& tick) override {
    msg::Header h;
    while (in_.pop(h)) {
      received.push_back(h.seq);
      stamps.push_back(h.stamp_ns);
    }
    if (log_ != nullptr) log_->push_back({spec_.name, tick.now_ns, tick.dt_ns, tick.index});
  }
  std::vector<uint64_t> received;
  std::vector<int64_t> stamps;

 private:
  TaskSpec spec_;
  Channel<msg::Header>& in_;
  Log* log_;
};

TaskSpec periodic(const std::string& name, int64_t period_ns, int priority, int64_t offset_ns = 0) {
  return TaskSpec{name, Periodic{period_ns, offset_ns}, priority, -1, 0};
}

int count_runs(const Log& log, const std::string& name) {
  int n = 0;
  for (const auto& e : log) n += e.task == name ? 1 : 0;
  return n;
}

TEST(LockstepRuntimeTest, PeriodicTasksRunAtTheirTicks) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  LoggingTask t1(periodic("p1", 1 * kNsPerMs, 4), log);
  LoggingTask t4(periodic("p4", 4 * kNsPerMs, 3), log);
  LoggingTask t10(periodic("p10", 10 * kNsPerMs, 2), log);
  LoggingTask t20(periodic("p20", 20 * kNsPerMs, 1), log);
  for (Task* t : {static_cast<Task*>(&t1), static_cast<Task*>(&t4), static_cast<Task*>(&t10),
                  static_cast<Task*>(&t20)}) {
    rt.add(*t);
  }
  std::atomic<bool> stop{false};
  // One second of ticks: t = 0, 1 ms, ..., 999 ms.
  const int64_t last = rt.run_until(kNsPerS - kBaseNs, stop);
  EXPECT_EQ(last, kNsPerS - kBaseNs);
  EXPECT_EQ(clock.now_ns(), kNsPerS - kBaseNs);
  EXPECT_EQ(t1.runs(), 1000);
  EXPECT_EQ(t4.runs(), 250);
  EXPECT_EQ(t10.runs(), 100);
  EXPECT_EQ(t20.runs(), 50);
  ASSERT_NE(rt.stats("p4"), nullptr);
  EXPECT_EQ(rt.stats("p4")->runs, 250u);
  EXPECT_EQ(rt.stats("p4")->lateness_ns.count(), 250u);
  EXPECT_EQ(rt.stats("p4")->lateness_ns.max(), 0);
  EXPECT_EQ(rt.stats("p20")->exec_ns.count(), 50u);
  EXPECT_EQ(rt.stats("nope"), nullptr);
  // Each run of p10 is at a multiple of 10 ms, with dt = period after the first and index = runs so far.
  uint64_t k = 0;
  for (const auto& e : log) {
    if (e.task != "p10") continue;
    EXPECT_EQ(e.now_ns, static_cast<int64_t>(k) * 10 * kNsPerMs);
    EXPECT_EQ(e.dt_ns, k == 0 ? 0 : 10 * kNsPerMs);
    EXPECT_EQ(e.index, k);
    ++k;
  }
  EXPECT_EQ(k, 100u);
}

TEST(LockstepRuntimeTest, OffsetDelaysFirstRelease) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  LoggingTask t(periodic("off", 10 * kNsPerMs, 0, 3 * kNsPerMs), log);
  rt.add(t);
  std::atomic<bool> stop{false};
  rt.run_until(99 * kNsPerMs, stop);
  ASSERT_EQ(log.size(), 10u);
  for (size_t i = 0; i < log.size(); ++i) EXPECT_EQ(log[i].now_ns, static_cast<int64_t>(3 + 10 * i) * kNsPerMs);
}

TEST(LockstepRuntimeTest, PriorityOrderWithinTickAndAddOrderForTies) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  LoggingTask low(periodic("low", kBaseNs, 1), log);
  LoggingTask tie_a(periodic("tie_a", kBaseNs, 5), log);
  LoggingTask high(periodic("high", kBaseNs, 9), log);
  LoggingTask tie_b(periodic("tie_b", kBaseNs, 5), log);
  LoggingTask tie_c(periodic("tie_c", kBaseNs, 5), log);
  rt.add(low);
  rt.add(tie_a);
  rt.add(high);
  rt.add(tie_b);
  rt.add(tie_c);
  std::atomic<bool> stop{false};
  rt.run_until(2 * kBaseNs, stop);
  const std::vector<std::string> order{"high", "tie_a", "tie_b", "tie_c", "low"};
  ASSERT_EQ(log.size(), 3 * order.size());
  for (size_t tick = 0; tick < 3; ++tick) {
    for (size_t i = 0; i < order.size(); ++i) {
      const auto& e = log[tick * order.size() + i];
      EXPECT_EQ(e.task, order[i]) << "tick " << tick;
      EXPECT_EQ(e.now_ns, static_cast<int64_t>(tick) * kBaseNs);
    }
  }
  ASSERT_EQ(rt.entries().size(), order.size());
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(rt.entries()[i].task->spec().name, order[i]);
}

TEST(LockstepRuntimeTest, OnDataTaskRunsInTheProducersTick) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  Channel<msg::Header> ch("prod->cons", 8);
  uint64_t seq = 0;
  // High-priority consumer: it still runs after the periodic tasks of the tick.
  ConsumerTask cons("cons", ch, &log, 100);
  LoggingTask prod(periodic("prod", 5 * kNsPerMs, 1), log, [&](const Tick& t) {
    msg::Header h;
    h.seq = seq++;
    h.stamp_ns = t.now_ns;
    ch.push(h);
  });
  rt.add(cons);
  rt.add(prod);
  std::atomic<bool> stop{false};
  rt.run_until(49 * kNsPerMs, stop);
  ASSERT_EQ(count_runs(log, "prod"), 10);
  ASSERT_EQ(count_runs(log, "cons"), 10);  // only in ticks with data
  for (size_t i = 0; i + 1 < log.size(); i += 2) {
    EXPECT_EQ(log[i].task, "prod");
    EXPECT_EQ(log[i + 1].task, "cons");
    EXPECT_EQ(log[i + 1].now_ns, log[i].now_ns);
  }
  ASSERT_EQ(cons.received.size(), 10u);
  for (size_t i = 0; i < cons.received.size(); ++i) {
    EXPECT_EQ(cons.received[i], i);
    EXPECT_EQ(cons.stamps[i], static_cast<int64_t>(i) * 5 * kNsPerMs);
  }
  EXPECT_EQ(ch.pushed(), 10u);
  EXPECT_EQ(ch.dropped(), 0u);
}

// An on-data task feeding another on-data task: the chain completes within the same tick.
class RelayTask : public Task {
 public:
  RelayTask(Channel<msg::Header>& in, Channel<msg::Header>& out, Log& log)
      : spec_{"relay", OnData{}, 0, -1, 0}, in_(in), out_(out), log_(log) {
    in_.set_wakeup(&wakeup());
  }
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !in_.empty(); }
  void step(const Tick& tick) override {
    msg::Header h;
    while (in_.pop(h)) out_.push(h);
    log_.push_back({spec_.name, tick.now_ns, tick.dt_ns, tick.index});
  }

 private:
  TaskSpec spec_;
  Channel<msg::Header>& in_;
  Channel<msg::Header>& out_;
  Log& log_;
};

TEST(LockstepRuntimeTest, OnDataChainCompletesWithinTick) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  Channel<msg::Header> a("prod->relay", 4);
  Channel<msg::Header> b("relay->sink", 4);
  // The sink is added before the relay, so it needs a second on-data round in the tick.
  ConsumerTask sink("sink", b, &log);
  RelayTask relay(a, b, log);
  LoggingTask prod(periodic("prod", 3 * kNsPerMs, 0), log, [&](const Tick& t) {
    msg::Header h;
    h.stamp_ns = t.now_ns;
    a.push(h);
  });
  rt.add(sink);
  rt.add(relay);
  rt.add(prod);
  std::atomic<bool> stop{false};
  rt.run_until(8 * kNsPerMs, stop);  // prod at 0, 3, 6 ms
  const Log expected{{"prod", 0, 0, 0},
                     {"relay", 0, 0, 0},
                     {"sink", 0, 0, 0},
                     {"prod", 3 * kNsPerMs, 3 * kNsPerMs, 1},
                     {"relay", 3 * kNsPerMs, 3 * kNsPerMs, 1},
                     {"sink", 3 * kNsPerMs, 3 * kNsPerMs, 1},
                     {"prod", 6 * kNsPerMs, 3 * kNsPerMs, 2},
                     {"relay", 6 * kNsPerMs, 3 * kNsPerMs, 2},
                     {"sink", 6 * kNsPerMs, 3 * kNsPerMs, 2}};
  EXPECT_EQ(log, expected);
}

TEST(LockstepRuntimeTest, StopFlagHonoredAfterTheTickThatSetIt) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  std::atomic<bool> stop{false};
  LoggingTask first(periodic("first", kBaseNs, 2), log, [&](const Tick& t) {
    if (t.now_ns == 7 * kNsPerMs) stop.store(true);
  });
  LoggingTask second(periodic("second", kBaseNs, 1), log);
  rt.add(first);
  rt.add(second);
  const int64_t last = rt.run_until(kNsPerS, stop);
  EXPECT_EQ(last, 7 * kNsPerMs);
  // Tick 7 ran to completion (both tasks), tick 8 never started.
  EXPECT_EQ(first.runs(), 8);
  EXPECT_EQ(second.runs(), 8);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().task, "second");
  EXPECT_EQ(log.back().now_ns, 7 * kNsPerMs);
  // With stop already set nothing runs.
  EXPECT_EQ(rt.run_until(kNsPerS, stop), 7 * kNsPerMs);
  EXPECT_EQ(first.runs(), 8);
  // Clearing it resumes at the next tick, not at the start.
  stop.store(false);
  EXPECT_EQ(rt.run_until(9 * kNsPerMs, stop), 9 * kNsPerMs);
  EXPECT_EQ(first.runs(), 10);
  EXPECT_EQ(log.back().now_ns, 9 * kNsPerMs);
}

TEST(LockstepRuntimeTest, RunUntilInPiecesEqualsOneRun) {
  auto run = [](const std::vector<int64_t>& ends) {
    VirtualClock clock;
    LockstepRuntime rt(clock, kBaseNs);
    Log log;
    LoggingTask a(periodic("a", 2 * kNsPerMs, 1), log);
    LoggingTask b(periodic("b", 3 * kNsPerMs, 0), log);
    rt.add(a);
    rt.add(b);
    std::atomic<bool> stop{false};
    for (int64_t end : ends) rt.run_until(end, stop);
    return log;
  };
  const Log whole = run({30 * kNsPerMs});
  EXPECT_EQ(run({4 * kNsPerMs, 5 * kNsPerMs, 17 * kNsPerMs, 30 * kNsPerMs}), whole);
  EXPECT_EQ(count_runs(whole, "a"), 16);
  EXPECT_EQ(count_runs(whole, "b"), 11);
}

TEST(LockstepRuntimeTest, AddRejectsBadPeriodsAndDuplicateNames) {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  LoggingTask odd(periodic("odd", 1'500'000, 0), log);
  LoggingTask sub(periodic("sub", 500'000, 0), log);
  LoggingTask zero(periodic("zero", 0, 0), log);
  LoggingTask neg(periodic("neg", -kBaseNs, 0), log);
  LoggingTask bad_offset(periodic("bad_offset", 2 * kBaseNs, 0, 300'000), log);
  LoggingTask neg_offset(periodic("neg_offset", 2 * kBaseNs, 0, -kBaseNs), log);
  EXPECT_THROW(rt.add(odd), std::invalid_argument);
  EXPECT_THROW(rt.add(sub), std::invalid_argument);
  EXPECT_THROW(rt.add(zero), std::invalid_argument);
  EXPECT_THROW(rt.add(neg), std::invalid_argument);
  EXPECT_THROW(rt.add(bad_offset), std::invalid_argument);
  EXPECT_THROW(rt.add(neg_offset), std::invalid_argument);
  EXPECT_TRUE(rt.entries().empty());

  LoggingTask ok(periodic("ekf", 4 * kBaseNs, 0), log);
  LoggingTask dup(periodic("ekf", 2 * kBaseNs, 3), log);
  EXPECT_NO_THROW(rt.add(ok));
  EXPECT_THROW(rt.add(dup), std::invalid_argument);
  Channel<msg::Header> ch("x", 2);
  ConsumerTask dup_on_data("ekf", ch, nullptr);
  EXPECT_THROW(rt.add(dup_on_data), std::invalid_argument);
  EXPECT_EQ(rt.entries().size(), 1u);
  try {
    rt.add(odd);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos) << e.what();
  }
}

Log run_mixed_graph() {
  VirtualClock clock;
  LockstepRuntime rt(clock, kBaseNs);
  Log log;
  Channel<msg::Header> ch("fast->cons", 4);
  uint64_t seq = 0;
  LoggingTask fast(periodic("fast", kBaseNs, 3), log, [&](const Tick& t) {
    if (t.index % 3 != 2) {  // irregular pattern of pushes
      msg::Header h;
      h.seq = seq++;
      h.stamp_ns = t.now_ns;
      ch.push(h);
    }
  });
  LoggingTask mid(periodic("mid", 4 * kBaseNs, 2, kBaseNs), log);
  LoggingTask slow(periodic("slow", 20 * kBaseNs, 2), log);
  ConsumerTask cons("cons", ch, &log);
  rt.add(cons);
  rt.add(slow);
  rt.add(fast);
  rt.add(mid);
  std::atomic<bool> stop{false};
  rt.run_until(200 * kNsPerMs, stop);
  for (uint64_t s : cons.received) log.push_back({"recv", static_cast<int64_t>(s), 0, 0});
  return log;
}

TEST(LockstepRuntimeTest, IdenticalRunsProduceIdenticalLogs) {
  const Log a = run_mixed_graph();
  const Log b = run_mixed_graph();
  EXPECT_GT(a.size(), 400u);
  EXPECT_EQ(a, b);
}

// ---------------------------------------------------------------------------------------------
// Real-time runtime. Counts are checked with ±5% slack (this VM has 2 shared cores); no
// assertion on latency values, only on bookkeeping.

class RtProducer : public Task {
 public:
  RtProducer(TaskSpec spec, Channel<msg::Header>* out, std::atomic<bool>* stop, uint64_t stop_after)
      : spec_(std::move(spec)), out_(out), stop_(stop), stop_after_(stop_after) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    if (runs == 0) first_now_ns = tick.now_ns;
    if (tick.index != runs) index_ok = false;
    if (runs > 0 && tick.dt_ns <= 0) dt_ok = false;
    ++runs;
    if (out_ != nullptr) {
      msg::Header h;
      h.seq = runs;
      h.stamp_ns = tick.now_ns;
      out_->push(h);
    }
    if (stop_ != nullptr && runs == stop_after_) stop_->store(true);
  }
  uint64_t runs = 0;
  int64_t first_now_ns = -1;
  bool index_ok = true;
  bool dt_ok = true;

 private:
  TaskSpec spec_;
  Channel<msg::Header>* out_;
  std::atomic<bool>* stop_;
  uint64_t stop_after_;
};

TEST(RealtimeRuntimeTest, RunsThreeTasksForThreeHundredMs) {
  MonotonicClock clock;
  RealtimeRuntime rt(clock, kBaseNs);
  Channel<msg::Header> ch("fast->cons", 64);
  RtProducer fast(periodic("fast", kNsPerMs, 50), &ch, nullptr, 0);
  RtProducer slow(periodic("slow", 4 * kNsPerMs, 40), nullptr, nullptr, 0);
  ConsumerTask cons("cons", ch, nullptr, 30);
  rt.add(fast);
  rt.add(slow);
  rt.add(cons);
  std::atomic<bool> stop{false};
  rt.run_for(300 * kNsPerMs, stop);
  // SCHED_FIFO may or may not be granted here; both paths must work.
  RecordProperty("realtime_scheduling", rt.realtime_scheduling() ? "yes" : "no");

  const TaskStats* fs = rt.stats("fast");
  const TaskStats* ss = rt.stats("slow");
  const TaskStats* cs = rt.stats("cons");
  ASSERT_NE(fs, nullptr);
  ASSERT_NE(ss, nullptr);
  ASSERT_NE(cs, nullptr);
  EXPECT_EQ(fs->runs, fast.runs);
  EXPECT_EQ(ss->runs, slow.runs);
  const auto describe = [](const TaskStats& st) {
    return "runs " + std::to_string(st.runs) + " missed " + std::to_string(st.missed) + " overruns " +
           std::to_string(st.overruns) + " lateness p50/p99/max ns " + std::to_string(st.lateness_ns.quantile(0.5)) +
           "/" + std::to_string(st.lateness_ns.quantile(0.99)) + "/" + std::to_string(st.lateness_ns.max());
  };
  RecordProperty("fast", describe(*fs));
  RecordProperty("slow", describe(*ss));
  // A periodic task never runs more often than it is released (300 and 75 releases in the window).
  EXPECT_LE(fs->runs, 300u) << describe(*fs);
  EXPECT_LE(ss->runs, 75u) << describe(*ss);
  // Every release is either run or counted as missed. The upper slack is for releases past the
  // end that the last late run skips and counts (see report: a known over-count).
  EXPECT_GE(fs->runs + fs->missed, 300u) << describe(*fs);
  EXPECT_LE(fs->runs + fs->missed, 360u) << describe(*fs);
  EXPECT_GE(ss->runs + ss->missed, 75u) << describe(*ss);
  EXPECT_LE(ss->runs + ss->missed, 90u) << describe(*ss);
  if (rt.realtime_scheduling()) {
    // On a quiet machine runs are within 5% of releases, but this VM stalls 2-30 ms at times
    // (DESIGN §6): with two extra CPU hogs SCHED_FIFO measured >= 84% run, so the bound is 60%.
    EXPECT_GE(fs->runs, 180u) << describe(*fs);
    EXPECT_GE(ss->runs, 45u) << describe(*ss);
  } else {
    // SCHED_OTHER on a loaded 2-core VM can miss many 1 ms releases (measured: 102 of 300 with
    // two CPU hogs); those are counted above, so only require that both tasks kept running.
    EXPECT_GT(fs->runs, 0u);
    EXPECT_GT(ss->runs, 0u);
  }
  EXPECT_EQ(fs->lateness_ns.count(), fs->runs);
  EXPECT_EQ(ss->lateness_ns.count(), ss->runs);
  EXPECT_EQ(fs->exec_ns.count(), fs->runs);
  EXPECT_GE(fs->lateness_ns.min(), 0);
  EXPECT_TRUE(fast.index_ok);
  EXPECT_TRUE(fast.dt_ok);
  EXPECT_GE(fast.first_now_ns, 0);  // time starts at the first release, not before
  EXPECT_GE(slow.first_now_ns, 0);

  EXPECT_GT(cs->runs, 0u);
  EXPECT_EQ(cs->lateness_ns.count(), cs->runs);
  // The consumer saw what the producer pushed, in order; anything left is still queued.
  std::vector<uint64_t> all = cons.received;
  msg::Header h;
  while (ch.pop(h)) all.push_back(h.seq);
  EXPECT_EQ(all.size() + ch.dropped(), fast.runs);
  for (size_t i = 1; i < all.size(); ++i) ASSERT_GT(all[i], all[i - 1]);
}

TEST(RealtimeRuntimeTest, StopFlagEndsTheRunEarly) {
  MonotonicClock clock;
  RealtimeRuntime rt(clock, kBaseNs);
  std::atomic<bool> stop{false};
  Channel<msg::Header> ch("fast->cons", 64);
  RtProducer fast(periodic("fast", kNsPerMs, 50), &ch, &stop, 30);
  ConsumerTask cons("cons", ch, nullptr, 30);
  rt.add(fast);
  rt.add(cons);
  rt.run_for(10 * kNsPerS, stop);  // would be 10000 runs if stop were ignored
  EXPECT_TRUE(stop.load());
  EXPECT_GE(fast.runs, 30u);
  EXPECT_LT(fast.runs, 2000u);
  EXPECT_EQ(rt.stats("fast")->runs, fast.runs);
}

TEST(ClockTest, VirtualAndMonotonicClocks) {
  VirtualClock v;
  EXPECT_EQ(v.now_ns(), 0);
  v.set(12'345);
  EXPECT_EQ(v.now_ns(), 12'345);
  MonotonicClock m;
  const int64_t a = m.now_ns();
  const int64_t b = m.now_ns();
  EXPECT_GE(a, 0);
  EXPECT_GE(b, a);
  m.reset_epoch(monotonic_now_ns() + kNsPerS);  // epoch in the future: time is negative
  EXPECT_LT(m.now_ns(), 0);
  const int64_t before = monotonic_now_ns();
  const int64_t reconstructed = m.epoch_ns() + m.now_ns();
  const int64_t after = monotonic_now_ns();
  EXPECT_LE(before, reconstructed);
  EXPECT_LE(reconstructed, after);
}

TEST(TimeTest, Conversions) {
  EXPECT_EQ(s_to_ns(1.5), 1'500'000'000);
  EXPECT_EQ(s_to_ns(-0.25), -250'000'000);
  EXPECT_EQ(s_to_ns(1e-9 * 0.6), 1);  // rounds to nearest
  EXPECT_EQ(s_to_ns(0.001), kNsPerMs);
  EXPECT_DOUBLE_EQ(ns_to_s(2'500'000'000), 2.5);
  EXPECT_DOUBLE_EQ(ns_to_us(1'500), 1.5);
  static_assert(s_to_ns(0.004) == 4 * kNsPerMs);
}

TEST(TaskTest, BudgetDefaultsToThePeriod) {
  EXPECT_EQ(budget_of(periodic("a", 4 * kNsPerMs, 0)), 4 * kNsPerMs);
  TaskSpec with_budget = periodic("b", 4 * kNsPerMs, 0);
  with_budget.budget_ns = 300'000;
  EXPECT_EQ(budget_of(with_budget), 300'000);
  EXPECT_EQ(budget_of(TaskSpec{"c", OnData{}, 0, -1, 0}), 0);
}

}  // namespace
}  // namespace swiftlet
