// SPDX-License-Identifier: Apache-2.0
#include "core/trace/chrome_trace_writer.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/clock.hpp"

namespace swiftlet::trace {

namespace {

// A flow whose last stage is this much older than the written horizon will not continue; its
// state is forgotten so the table stays bounded over a long run.
constexpr int64_t kFlowForgetNs = kNsPerS;
constexpr size_t kChunkBytes = 1 << 16;

void append_int(std::string& s, int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}

void append_uint(std::string& s, uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}

}  // namespace

ChromeTraceWriter::ChromeTraceWriter(Tracer& tracer, int64_t holdback_ns)
    : tracer_(tracer), holdback_ns_(holdback_ns) {}

ChromeTraceWriter::~ChromeTraceWriter() {
  if (file_ != nullptr) close();
}

bool ChromeTraceWriter::open(const std::string& path) {
  if (file_ != nullptr) close();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) return false;
  ok_ = true;
  first_record_ = true;
  tracks_named_ = 0;
  events_written_ = 0;
  pending_.clear();
  flows_.clear();
  out_.clear();
  out_ += "{\"traceEvents\":[\n";
  begin_record();
  out_ += "{\"ph\":\"M\",\"name\":\"process_name\",\"pid\":1,\"tid\":0,\"args\":{\"name\":\"swiftlet\"}}";
  write_new_track_names();
  flush_chunk(true);
  return ok_;
}

const std::string& ChromeTraceWriter::quoted_name(uint16_t name_id) {
  auto it = quoted_.find(name_id);
  if (it == quoted_.end()) it = quoted_.emplace(name_id, nlohmann::json(name_of(name_id)).dump()).first;
  return it->second;
}

void ChromeTraceWriter::begin_record() {
  if (!first_record_) out_ += ",\n";
  first_record_ = false;
}

// Chrome trace time is µs; three decimals keep the ns the rings recorded.
void ChromeTraceWriter::append_ts(const char* key, int64_t ns) {
  out_ += ",\"";
  out_ += key;
  out_ += "\":";
  if (ns < 0) {
    out_ += '-';
    ns = -ns;
  }
  append_int(out_, ns / kNsPerUs);
  const auto frac = static_cast<int>(ns % kNsPerUs);
  out_ += '.';
  out_ += static_cast<char>('0' + frac / 100);
  out_ += static_cast<char>('0' + frac / 10 % 10);
  out_ += static_cast<char>('0' + frac % 10);
}

void ChromeTraceWriter::write_new_track_names() {
  for (; tracks_named_ < tracer_.track_count(); ++tracks_named_) {
    const auto tid = static_cast<int64_t>(tracks_named_);
    const std::string name = nlohmann::json(tracer_.track_name(static_cast<uint16_t>(tracks_named_))).dump();
    begin_record();
    out_ += "{\"ph\":\"M\",\"name\":\"thread_name\",\"pid\":1,\"tid\":";
    append_int(out_, tid);
    out_ += ",\"args\":{\"name\":" + name + "}}";
    // Perfetto orders threads by this index: track order is the runtime's priority order.
    begin_record();
    out_ += "{\"ph\":\"M\",\"name\":\"thread_sort_index\",\"pid\":1,\"tid\":";
    append_int(out_, tid);
    out_ += ",\"args\":{\"sort_index\":";
    append_int(out_, tid);
    out_ += "}}";
  }
}

void ChromeTraceWriter::pop_all() {
  scratch_.resize(1024);
  for (size_t t = 0; t < tracer_.track_count(); ++t) {
    TraceBuffer& b = tracer_.buffer(static_cast<uint16_t>(t));
    size_t n = 0;
    while ((n = b.pop(scratch_.data(), scratch_.size())) > 0) pending_.insert(pending_.end(), scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

void ChromeTraceWriter::write_flow(const Event& e, char phase, uint16_t flow_name_id) {
  begin_record();
  out_ += "{\"ph\":\"";
  out_ += phase;
  out_ += "\",\"name\":";
  out_ += quoted_name(flow_name_id);
  out_ += ",\"cat\":\"flow\",\"id\":";
  append_uint(out_, e.trace_id);
  out_ += ",\"pid\":1,\"tid\":";
  append_int(out_, e.track_id);
  append_ts("ts", e.ts_ns - tracer_.epoch_ns());
  if (phase == 'f') out_ += ",\"bp\":\"e\"";
  out_ += '}';
}

void ChromeTraceWriter::write_event(const Event& e) {
  const int64_t ts = e.ts_ns - tracer_.epoch_ns();
  if (e.kind == static_cast<uint8_t>(EventKind::kSlice)) {
    begin_record();
    out_ += "{\"ph\":\"X\",\"name\":";
    out_ += quoted_name(e.name_id);
    out_ += ",\"cat\":\"task\",\"pid\":1,\"tid\":";
    append_int(out_, e.track_id);
    append_ts("ts", ts);
    append_ts("dur", e.dur_ns);
    // The step's time on the runtime's clock (sim time in lockstep): match a slice to the log.
    out_ += ",\"args\":{\"t_ns\":";
    append_uint(out_, e.trace_id);
    out_ += "}}";
  } else if (e.kind == static_cast<uint8_t>(EventKind::kStage)) {
    begin_record();
    out_ += "{\"ph\":\"i\",\"s\":\"t\",\"name\":";
    out_ += quoted_name(e.name_id);
    out_ += ",\"cat\":\"stage\",\"pid\":1,\"tid\":";
    append_int(out_, e.track_id);
    append_ts("ts", ts);
    out_ += ",\"args\":{\"trace_id\":";
    append_uint(out_, e.trace_id);
    out_ += "}}";
    if (e.trace_id == 0) return;
    // Every event of one flow carries the origin stage's name: Perfetto matches v1 flow events
    // on (cat, name, id).
    auto it = flows_.find(e.trace_id);
    if (it == flows_.end()) {
      flows_.emplace(e.trace_id, Flow{e.name_id, tracer_.is_terminal(e.name_id), e.ts_ns});
      write_flow(e, 's', e.name_id);
    } else if (!it->second.ended) {
      it->second.ended = tracer_.is_terminal(e.name_id);
      it->second.last_ts_ns = e.ts_ns;
      write_flow(e, it->second.ended ? 'f' : 't', it->second.origin_name_id);
    }
  } else if (e.kind == static_cast<uint8_t>(EventKind::kCounter)) {
    const double value = std::bit_cast<double>(e.trace_id);
    if (!std::isfinite(value)) return;  // JSON has no infinity: "no value" is a gap in the track
    begin_record();
    out_ += "{\"ph\":\"C\",\"name\":";
    out_ += quoted_name(e.name_id);
    out_ += ",\"cat\":\"counter\",\"pid\":1,\"tid\":";
    append_int(out_, e.track_id);
    append_ts("ts", ts);
    out_ += ",\"args\":{\"value\":";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", value);
    out_ += buf;
    out_ += "}}";
  } else {
    return;
  }
  ++events_written_;
}

size_t ChromeTraceWriter::write_before(int64_t cutoff_ns) {
  std::stable_sort(pending_.begin(), pending_.end(), [](const Event& a, const Event& b) { return a.ts_ns < b.ts_ns; });
  const auto end = std::partition_point(pending_.begin(), pending_.end(), [&](const Event& e) { return e.ts_ns < cutoff_ns; });
  const uint64_t before = events_written_;
  for (auto it = pending_.begin(); it != end; ++it) {
    write_event(*it);
    flush_chunk(false);
  }
  pending_.erase(pending_.begin(), end);
  if (cutoff_ns != std::numeric_limits<int64_t>::max()) {
    std::erase_if(flows_, [&](const auto& kv) { return kv.second.last_ts_ns < cutoff_ns - kFlowForgetNs; });
  }
  return static_cast<size_t>(events_written_ - before);
}

void ChromeTraceWriter::flush_chunk(bool force) {
  if (file_ == nullptr || out_.empty() || (!force && out_.size() < kChunkBytes)) return;
  if (std::fwrite(out_.data(), 1, out_.size(), file_) != out_.size()) ok_ = false;
  out_.clear();
}

size_t ChromeTraceWriter::drain() {
  if (file_ == nullptr) return 0;
  write_new_track_names();
  pop_all();
  const size_t n = write_before(monotonic_now_ns() - holdback_ns_);
  flush_chunk(true);
  return n;
}

bool ChromeTraceWriter::close() {
  if (file_ == nullptr) return false;
  write_new_track_names();
  pop_all();
  write_before(std::numeric_limits<int64_t>::max());
  nlohmann::json per_track = nlohmann::json::object();
  for (size_t t = 0; t < tracer_.track_count(); ++t) {
    per_track[tracer_.track_name(static_cast<uint16_t>(t))] = tracer_.dropped(static_cast<uint16_t>(t));
  }
  out_ += "\n],\"displayTimeUnit\":\"ns\",\"otherData\":{\"dropped_events\":";
  append_uint(out_, tracer_.dropped_total());
  out_ += ",\"dropped_per_track\":" + per_track.dump() + "}}\n";
  flush_chunk(true);
  if (std::fclose(file_) != 0) ok_ = false;
  file_ = nullptr;
  return ok_;
}

}  // namespace swiftlet::trace
