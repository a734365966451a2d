// SPDX-License-Identifier: Apache-2.0
// Latency tracing (DESIGN §4): the lockstep runtime with a tracer writes Chrome trace JSON with
// one "X" per task run, thread names, stages inside their slices and s/t/f flow chains for a
// trace_id crossing three tasks through channels; full rings count drops and the JSON stays
// valid; the real-time runtime traces too; without a tracer nothing is recorded or changed.
#include <gtest/gtest.h>

#include <limits>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <cstdio>
#include <tuple>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/channel.hpp"
#include "core/clock.hpp"
#include "core/msg/header.hpp"
#include "core/runtime.hpp"
#include "core/msg/time.hpp"
#include "core/trace/chrome_trace_writer.hpp"
#include "core/trace/trace_writer_task.hpp"
#include "core/trace/tracer.hpp"

namespace swiftlet {
namespace {

using nlohmann::json;

// Periodic source: one sample per run, a new trace_id each, stage "sample".
class SourceTask final : public Task {
 public:
  SourceTask(Channel<msg::Header>& out, int64_t period_ns = kNsPerMs)
      : spec_{"source", Periodic{period_ns, 0}, 30, -1, 0}, out_(out) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    msg::Header h;
    h.stamp_ns = tick.now_ns;
    h.seq = next_id_;
    h.trace_id = next_id_++;
    trace_stage(kSample, h.trace_id);
    out_.push(h);
  }

 private:
  const uint16_t kSample = trace_name("sample");
  TaskSpec spec_;
  Channel<msg::Header>& out_;
  uint64_t next_id_ = 1;
};

// On-data middle stage: forwards every sample, stage "filter".
class FilterTask final : public Task {
 public:
  FilterTask(Channel<msg::Header>& in, Channel<msg::Header>& out)
      : spec_{"filter", OnData{}, 20, -1, 0}, in_(in), out_(out) {
    in_.set_wakeup(&wakeup());
  }
  const TaskSpec& spec() const override { return spec_; }
  bool has_input() const override { return !in_.empty(); }
  void step(const Tick& /*tick*/) override {
    msg::Header h;
    while (in_.pop(h)) {
      trace_stage(kFilter, h.trace_id);
      out_.push(h);
    }
  }

 private:
  const uint16_t kFilter = trace_name("filter");
  TaskSpec spec_;
  Channel<msg::Header>& in_;
  Channel<msg::Header>& out_;
};

// Periodic sink at half the rate: takes the newest sample, terminal stage "command".
class SinkTask final : public Task {
 public:
  explicit SinkTask(Channel<msg::Header>& in) : spec_{"sink", Periodic{2 * kNsPerMs, 0}, 10, -1, 0}, in_(in) {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& /*tick*/) override {
    msg::Header h;
    if (in_.pop_latest(h)) {
      trace_stage(kCommand, h.trace_id);
      received.push_back(h.trace_id);
    }
  }
  static uint16_t command_id() { return trace_name("command"); }
  std::vector<uint64_t> received;

 private:
  const uint16_t kCommand = trace_name("command");
  TaskSpec spec_;
  Channel<msg::Header>& in_;
};

struct Graph {
  Channel<msg::Header> a{"source->filter", 64};
  Channel<msg::Header> b{"filter->sink", 64};
  SourceTask source{a};
  FilterTask filter{a, b};
  SinkTask sink{b};
  void add_to(RuntimeBase& rt) {
    rt.add(source);
    rt.add(filter);
    rt.add(sink);
  }
};

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(testing::TempDir()) / name).string();
}

json load(const std::string& path) {
  // stdio rather than an istream: libstdc++'s streambuf trips -Wnull-dereference here.
  std::string text;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  return json::parse(text);  // throws (fails the test) on invalid JSON
}

struct Parsed {
  std::map<int, std::string> thread_names;
  std::map<std::string, std::vector<json>> by_phase;
  std::map<int, std::vector<json>> slices_by_tid;
};

Parsed parse(const json& doc) {
  Parsed p;
  EXPECT_EQ(doc.at("displayTimeUnit"), "ns");
  for (const json& e : doc.at("traceEvents")) {
    const std::string ph = e.at("ph");
    if (ph == "M" && e.at("name") == "thread_name") p.thread_names[e.at("tid")] = e.at("args").at("name");
    p.by_phase[ph].push_back(e);
    if (ph == "X") p.slices_by_tid[e.at("tid")].push_back(e);
  }
  return p;
}

int tid_of(const Parsed& p, const std::string& name) {
  for (const auto& [tid, n] : p.thread_names) {
    if (n == name) return tid;
  }
  return -1;
}

size_t count_slices(const Parsed& p, const std::string& task) {
  const auto it = p.slices_by_tid.find(tid_of(p, task));
  return it == p.slices_by_tid.end() ? 0 : it->second.size();
}

// True if (tid, ts) lies within some slice of that tid.
bool inside_a_slice(const Parsed& p, int tid, double ts_us) {
  const auto it = p.slices_by_tid.find(tid);
  if (it == p.slices_by_tid.end()) return false;
  for (const json& s : it->second) {
    const double t0 = s.at("ts");
    const double d = s.at("dur");
    if (ts_us >= t0 && ts_us <= t0 + d) return true;
  }
  return false;
}

TEST(Trace, LockstepThreeTasksSlicesStagesAndFlows) {
  Graph g;
  VirtualClock clock;
  LockstepRuntime rt(clock, kNsPerMs);
  g.add_to(rt);
  trace::Tracer tracer;
  tracer.add_terminal_stage(SinkTask::command_id());
  rt.set_tracer(&tracer);
  const std::string path = temp_path("lockstep_trace.json");
  trace::ChromeTraceWriter writer(tracer);
  ASSERT_TRUE(writer.open(path));
  std::atomic<bool> stop{false};
  // In 10 ms chunks with a drain between, as a long run would (drain does not touch tasks).
  for (int64_t t = 10 * kNsPerMs; t <= 100 * kNsPerMs; t += 10 * kNsPerMs) {
    rt.run_until(t, stop);
    writer.drain();
  }
  ASSERT_TRUE(writer.close());
  EXPECT_EQ(writer.dropped(), 0u);

  Parsed p = parse(load(path));
  // Ticks 0..100 ms: the source and the on-data filter run 101 times, the 2 ms sink 51 times.
  EXPECT_EQ(count_slices(p, "source"), 101u);
  EXPECT_EQ(count_slices(p, "filter"), 101u);
  EXPECT_EQ(count_slices(p, "sink"), 51u);
  EXPECT_EQ(count_slices(p, "source"), rt.stats("source")->runs);
  EXPECT_EQ(count_slices(p, "sink"), rt.stats("sink")->runs);
  ASSERT_EQ(p.thread_names.size(), 3u);
  for (const auto& [tid, name] : p.thread_names) {
    for (const json& s : p.slices_by_tid.at(tid)) EXPECT_EQ(s.at("name"), name);
  }

  // Stages: 101 samples, 101 filtered, one command per sink run that found data.
  ASSERT_EQ(p.by_phase.at("i").size(), 101u + 101u + g.sink.received.size());
  for (const json& st : p.by_phase.at("i")) {
    EXPECT_TRUE(inside_a_slice(p, st.at("tid"), st.at("ts"))) << st.dump();
  }

  // Flows: every trace_id starts at the source; those the sink consumed end there, through the filter.
  std::map<uint64_t, std::vector<json>> flows;
  for (const char* ph : {"s", "t", "f"}) {
    for (const json& e : p.by_phase[ph]) {
      EXPECT_EQ(e.at("cat"), "flow");
      EXPECT_EQ(e.at("name"), "sample");
      EXPECT_TRUE(inside_a_slice(p, e.at("tid"), e.at("ts"))) << e.dump();
      flows[e.at("id").get<uint64_t>()].push_back(e);
    }
  }
  EXPECT_EQ(p.by_phase["s"].size(), 101u);
  ASSERT_FALSE(g.sink.received.empty());
  EXPECT_EQ(p.by_phase["f"].size(), g.sink.received.size());
  for (const uint64_t id : g.sink.received) {
    auto chain = flows.at(id);
    std::sort(chain.begin(), chain.end(),
              [](const json& x, const json& y) { return x.at("ts").get<double>() < y.at("ts").get<double>(); });
    ASSERT_EQ(chain.size(), 3u) << id;
    EXPECT_EQ(chain[0].at("ph"), "s");
    EXPECT_EQ(chain[0].at("tid"), tid_of(p, "source"));
    EXPECT_EQ(chain[1].at("ph"), "t");
    EXPECT_EQ(chain[1].at("tid"), tid_of(p, "filter"));
    EXPECT_EQ(chain[2].at("ph"), "f");
    EXPECT_EQ(chain[2].at("tid"), tid_of(p, "sink"));
    EXPECT_EQ(chain[2].at("bp"), "e");
  }
}

// A task that samples a value per run: counter events ("C") inside its slices, with the value;
// a non-finite sample is a gap (JSON has no infinity).
class GaugeTask final : public Task {
 public:
  GaugeTask() : spec_{"gauge", Periodic{kNsPerMs, 0}, 10, -1, 0} {}
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override {
    const auto k = static_cast<double>(tick.now_ns / kNsPerMs);
    trace_counter(kGauge, k == 3.0 ? std::numeric_limits<double>::infinity() : 0.5 * k);
  }

 private:
  const uint16_t kGauge = trace_name("gauge_value");
  TaskSpec spec_;
};

TEST(Trace, CountersAreSampledInsideTheirSlices) {
  GaugeTask gauge;
  VirtualClock clock;
  LockstepRuntime rt(clock, kNsPerMs);
  rt.add(gauge);
  trace::Tracer tracer;
  rt.set_tracer(&tracer);
  const std::string path = temp_path("counter_trace.json");
  trace::ChromeTraceWriter writer(tracer);
  ASSERT_TRUE(writer.open(path));
  std::atomic<bool> stop{false};
  rt.run_until(9 * kNsPerMs, stop);
  ASSERT_TRUE(writer.close());
  Parsed p = parse(load(path));
  const auto& counters = p.by_phase["C"];
  ASSERT_EQ(counters.size(), 9u);  // runs 0..9, without the infinite one
  std::vector<double> values;
  for (const json& c : counters) {
    EXPECT_EQ(c.at("name"), "gauge_value");
    EXPECT_EQ(c.at("cat"), "counter");
    EXPECT_TRUE(inside_a_slice(p, c.at("tid"), c.at("ts"))) << c.dump();
    values.push_back(c.at("args").at("value").get<double>());
  }
  std::sort(values.begin(), values.end());
  EXPECT_EQ(values, (std::vector<double>{0.0, 0.5, 1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5}));
}

TEST(Trace, FullRingDropsAndJsonStaysValid) {
  Channel<msg::Header> out{"out", 256};
  SourceTask source{out};
  VirtualClock clock;
  LockstepRuntime rt(clock, kNsPerMs);
  rt.add(source);
  trace::Tracer tracer(16);
  rt.set_tracer(&tracer);
  const std::string path = temp_path("overflow_trace.json");
  trace::ChromeTraceWriter writer(tracer);
  ASSERT_TRUE(writer.open(path));
  std::atomic<bool> stop{false};
  rt.run_until(99 * kNsPerMs, stop);  // 100 runs = 200 events (stage + slice) into 16 slots
  ASSERT_TRUE(writer.close());
  EXPECT_EQ(tracer.dropped_total(), 200u - 16u);
  const json doc = load(path);
  Parsed p = parse(doc);
  EXPECT_EQ(p.by_phase.at("X").size() + p.by_phase.at("i").size(), 16u);
  EXPECT_EQ(doc.at("otherData").at("dropped_events"), 184);
  EXPECT_EQ(doc.at("otherData").at("dropped_per_track").at("source"), 184);
  // After a drain the ring accepts events again.
  rt.run_until(100 * kNsPerMs, stop);
  trace::Event e;
  EXPECT_EQ(tracer.buffer(0).pop(&e, 1), 1u);
}

TEST(Trace, FlowRolesFollowTimeNotDrainOrderAndEndOnce) {
  trace::Tracer tracer;
  const uint16_t a = tracer.add_track("a");
  const uint16_t b = tracer.add_track("b \"quoted\"");
  const uint16_t start = trace::intern("start");
  const uint16_t end = trace::intern("end");
  tracer.add_terminal_stage(end);
  trace::TaskTrace ta;
  trace::TaskTrace tb;
  // Synthetic slice times: stages at the slice's begin + 1, 2, ... ns.
  const trace::TaskTrace::WallClock zero = [] { return int64_t{0}; };
  ta.attach(&tracer.buffer(a), a, trace::intern("a"), zero);
  tb.attach(&tracer.buffer(b), b, trace::intern("b"), zero);
  const int64_t t0 = tracer.epoch_ns();
  // Track b (later in time) is filled first; the end stage repeats for the same id.
  tb.begin_slice(t0 + 5000);
  tb.stage(end, 7);
  tb.end_slice(t0 + 6000);
  tb.begin_slice(t0 + 7000);
  tb.stage(end, 7);
  tb.end_slice(t0 + 8000);
  ta.begin_slice(t0 + 1000);
  ta.stage(start, 7);
  ta.stage(start, 0);  // trace_id 0: a stage with no flow
  ta.end_slice(t0 + 1001);  // shorter than its two stages: stretched to contain them
  const std::string path = temp_path("roles_trace.json");
  trace::ChromeTraceWriter writer(tracer);
  ASSERT_TRUE(writer.open(path));
  ASSERT_TRUE(writer.close());
  Parsed p = parse(load(path));
  EXPECT_EQ(p.thread_names.at(b), "b \"quoted\"");
  ASSERT_EQ(p.by_phase["s"].size(), 1u);
  EXPECT_EQ(p.by_phase["s"][0].at("tid"), a);
  EXPECT_DOUBLE_EQ(p.by_phase["s"][0].at("ts").get<double>(), 1.001);
  EXPECT_TRUE(p.by_phase["t"].empty());
  ASSERT_EQ(p.by_phase["f"].size(), 1u);  // the repeated end stage starts no second flow
  EXPECT_EQ(p.by_phase["f"][0].at("tid"), b);
  EXPECT_DOUBLE_EQ(p.by_phase["f"][0].at("ts").get<double>(), 5.001);
  EXPECT_EQ(p.by_phase["i"].size(), 4u);
  const json& slice_a = p.slices_by_tid.at(a).at(0);
  EXPECT_DOUBLE_EQ(slice_a.at("ts").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(slice_a.at("dur").get<double>(), 0.003);
}

TEST(Trace, PeriodicDrainHoldsBackRecentEvents) {
  trace::Tracer tracer;
  const uint16_t a = tracer.add_track("a");
  trace::TaskTrace ta;
  ta.attach(&tracer.buffer(a), a, trace::intern("a"));
  const std::string path = temp_path("holdback_trace.json");
  trace::ChromeTraceWriter writer(tracer, kNsPerS);
  ASSERT_TRUE(writer.open(path));
  const int64_t now = monotonic_now_ns();
  ta.begin_slice(now - 2 * kNsPerS);  // old enough to write
  ta.end_slice(now - 2 * kNsPerS + 10);
  ta.begin_slice(now);  // within the holdback
  ta.end_slice(now + 10);
  EXPECT_EQ(writer.drain(), 1u);
  EXPECT_EQ(writer.drain(), 0u);
  ASSERT_TRUE(writer.close());
  EXPECT_EQ(writer.events_written(), 2u);
  EXPECT_EQ(parse(load(path)).by_phase.at("X").size(), 2u);
}

// A consumer whose slice began before the producer published (it was still draining its input)
// stamps the sample's stage when it handles it: after the producer's, so the flow starts there.
int64_t g_fake_wall_ns = 0;
TEST(Trace, StagesAreStampedWhenTheyHappenNotAtTheSliceStart) {
  trace::Tracer tracer;
  const uint16_t producer = tracer.add_track("producer");
  const uint16_t consumer = tracer.add_track("consumer");
  const uint16_t made = trace::intern("made");
  const uint16_t used = trace::intern("used");
  tracer.add_terminal_stage(used);
  const trace::TaskTrace::WallClock fake = [] { return g_fake_wall_ns; };
  trace::TaskTrace tp;
  trace::TaskTrace tc;
  tp.attach(&tracer.buffer(producer), producer, trace::intern("producer"), fake);
  tc.attach(&tracer.buffer(consumer), consumer, trace::intern("consumer"), fake);
  const int64_t t0 = tracer.epoch_ns();
  tc.begin_slice(t0 + 1000);  // the consumer starts draining
  g_fake_wall_ns = t0 + 3000;
  tp.begin_slice(t0 + 2000);  // meanwhile, on another core, the producer publishes id 9
  tp.stage(made, 9);
  tp.end_slice(t0 + 3500);
  g_fake_wall_ns = t0 + 4000;
  tc.stage(used, 9);  // the consumer pops it
  tc.stage(used, 0);  // same clock reading: still after the previous stage (id 0: no flow)
  g_fake_wall_ns = t0 + 4500;
  tc.end_slice(t0 + 4001);  // closed by a clock read before the last stage: stretched to it
  const std::string path = temp_path("stamped_when_trace.json");
  trace::ChromeTraceWriter writer(tracer);
  ASSERT_TRUE(writer.open(path));
  ASSERT_TRUE(writer.close());
  Parsed p = parse(load(path));
  ASSERT_EQ(p.by_phase["s"].size(), 1u);
  EXPECT_EQ(p.by_phase["s"][0].at("tid"), producer);
  EXPECT_DOUBLE_EQ(p.by_phase["s"][0].at("ts").get<double>(), 3.0);
  ASSERT_EQ(p.by_phase["f"].size(), 1u);
  EXPECT_EQ(p.by_phase["f"][0].at("tid"), consumer);
  EXPECT_DOUBLE_EQ(p.by_phase["f"][0].at("ts").get<double>(), 4.0);
  for (const json& st : p.by_phase["i"]) EXPECT_TRUE(inside_a_slice(p, st.at("tid"), st.at("ts")));
}

TEST(Trace, RealtimeRuntimeWritesValidTrace) {
  Graph g;
  MonotonicClock clock;
  RealtimeRuntime rt(clock, kNsPerMs);
  g.add_to(rt);
  trace::Tracer tracer;
  tracer.add_terminal_stage(SinkTask::command_id());
  const std::string path = temp_path("realtime_trace.json");
  trace::ChromeTraceWriter writer(tracer, 5 * kNsPerMs);
  trace::TraceWriterTask writer_task(writer, 10 * kNsPerMs);  // drains on its own thread meanwhile
  rt.add(writer_task);
  rt.set_tracer(&tracer);
  ASSERT_TRUE(writer.open(path));
  std::atomic<bool> stop{false};
  rt.run_for(60 * kNsPerMs, stop);
  ASSERT_TRUE(writer.close());
  ASSERT_EQ(tracer.dropped_total(), 0u);
  Parsed p = parse(load(path));
  ASSERT_EQ(p.thread_names.size(), 4u);
  for (const char* task : {"source", "filter", "sink", "trace_writer"}) {
    EXPECT_EQ(count_slices(p, task), rt.stats(task)->runs) << task;
    EXPECT_GT(rt.stats(task)->runs, 0u) << task;
  }
  for (const json& st : p.by_phase["i"]) EXPECT_TRUE(inside_a_slice(p, st.at("tid"), st.at("ts")));
  // Every ended flow came from the source (s) through the filter (t).
  std::map<uint64_t, std::string> first_phase;
  for (const json& e : p.by_phase["s"]) {
    EXPECT_EQ(e.at("tid"), tid_of(p, "source"));
    first_phase[e.at("id").get<uint64_t>()] = "s";
  }
  for (const json& e : p.by_phase["f"]) {
    EXPECT_EQ(e.at("tid"), tid_of(p, "sink"));
    EXPECT_EQ(first_phase.count(e.at("id").get<uint64_t>()), 1u) << e.dump();
  }
  EXPECT_FALSE(p.by_phase["f"].empty());
}

TEST(Trace, NoTracerRecordsNothingAndChangesNothing) {
  auto run = [](bool with_tracer, trace::Tracer& tracer) {
    Graph g;
    VirtualClock clock;
    LockstepRuntime rt(clock, kNsPerMs);
    g.add_to(rt);
    if (with_tracer) {
      rt.set_tracer(&tracer);
    } else {
      rt.set_tracer(&tracer);
      rt.set_tracer(nullptr);  // detached again: tracks exist but must stay empty
    }
    std::atomic<bool> stop{false};
    rt.run_until(50 * kNsPerMs, stop);
    EXPECT_EQ(rt.tracer(), with_tracer ? &tracer : nullptr);
    return std::make_tuple(g.sink.received, rt.stats("source")->runs, rt.stats("filter")->runs, rt.stats("sink")->runs);
  };
  trace::Tracer traced;
  trace::Tracer untraced;
  EXPECT_EQ(run(true, traced), run(false, untraced));
  trace::Event e;
  ASSERT_EQ(untraced.track_count(), 3u);
  for (uint16_t t = 0; t < 3; ++t) EXPECT_EQ(untraced.buffer(t).pop(&e, 1), 0u);
  EXPECT_EQ(traced.buffer(0).pop(&e, 1), 1u);
}

}  // namespace
}  // namespace swiftlet
