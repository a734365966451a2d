// SPDX-License-Identifier: Apache-2.0
// The output side of a task, written once: fan-out to one SPSC channel per consumer (DESIGN §3),
// the message's sequence number, its recorder topic, and the trace header (trace_id, wall_ns)
// carried over from the input that caused it, so flows and latencies follow a sample through
// the graph. Wired at start-up (connect, record_to); publish() is allocation- and lock-free.
#pragma once
#include <cstdint>
#include <vector>

#include "core/channel.hpp"
#include "core/clock.hpp"
#include "core/histogram.hpp"
#include "core/msg/header.hpp"
#include "core/recorder.hpp"

namespace swiftlet {

template <class Msg>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(std::vector<Channel<Msg>*> to) : to_(std::move(to)) {}
  void connect(Channel<Msg>* ch) {
    if (ch != nullptr) to_.push_back(ch);
  }
  void record_to(Recorder::Topic<Msg>* topic) { rec_ = topic; }

  // Numbers `m` (header.seq) and publishes it.
  void publish(int64_t now_ns, Msg& m) {
    m.header.seq = seq_++;
    forward(now_ns, m);
  }
  // Publishes `m` as it is (a sensor sample keeps its driver's numbering).
  void forward(int64_t now_ns, const Msg& m) {
    for (auto* ch : to_) ch->push(m);
    if (rec_ != nullptr) rec_->push(now_ns, m);
  }

 private:
  std::vector<Channel<Msg>*> to_;
  Recorder::Topic<Msg>* rec_ = nullptr;
  uint64_t seq_ = 0;
};

// `h` continues the trace of `cause` (the sample whose processing produced it).
inline void continue_trace(msg::Header& h, const msg::Header& cause) {
  h.trace_id = cause.trace_id;
  h.wall_ns = cause.wall_ns;
}

// Latency from a sample's entry into the graph (its wall_ns, stamped by sensor_io) to now, on
// the latency clock (core/clock.hpp).
inline void record_latency(Histogram& h, const msg::Header& cause) {
  if (cause.wall_ns > 0) h.record(latency_clock_now_ns() - cause.wall_ns);
}

}  // namespace swiftlet
