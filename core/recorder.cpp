// SPDX-License-Identifier: Apache-2.0
#include "core/recorder.hpp"

#include <algorithm>

namespace swiftlet {

bool Recorder::open(const std::string& path, std::string& error) {
  mcap::Writer::Options options;
  options.profile = "";
  options.library = "swiftlet";
  open_ = writer_.open(path, options, error);
  return open_;
}

uint16_t Recorder::schema_for(const std::string& name, const std::string& json_schema) {
  for (const auto& [n, id] : schemas_) {
    if (n == name) return id;
  }
  const uint16_t id = writer_.add_schema(name, "jsonschema", json_schema);
  schemas_.emplace_back(name, id);
  return id;
}

void Recorder::write_now(const std::string& topic, const std::string& schema_name, const std::string& schema_json,
                         int64_t log_time_ns, const std::string& json) {
  const uint16_t schema = schema_for(schema_name, schema_json);
  const uint16_t channel = writer_.add_channel(schema, topic, "json");
  mcap::Message m;
  m.channel_id = channel;
  m.sequence = 0;
  m.log_time_ns = static_cast<uint64_t>(std::max<int64_t>(log_time_ns, 0));
  m.publish_time_ns = m.log_time_ns;
  m.data = json;
  if (!writer_.write(m)) ++write_errors_;
}

void Recorder::drain() {
  if (!open_) return;
  pending_.clear();
  for (auto& t : topics_) t->drain(pending_);
  // Stable: equal log times keep topic order, so the file is deterministic in lockstep.
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const TopicBase::Pending& a, const TopicBase::Pending& b) { return a.log_time_ns < b.log_time_ns; });
  mcap::Message m;
  for (auto& p : pending_) {
    m.channel_id = p.channel_id;
    m.sequence = p.sequence;
    m.log_time_ns = static_cast<uint64_t>(std::max<int64_t>(p.log_time_ns, 0));
    m.publish_time_ns = m.log_time_ns;
    m.data = std::move(p.data);
    if (!writer_.write(m)) ++write_errors_;
  }
}

void Recorder::flush() {
  if (open_ && !writer_.flush_chunk()) ++write_errors_;
}

bool Recorder::close(std::string& error) {
  if (!open_) return true;
  drain();
  open_ = false;
  return writer_.close(error);
}

std::vector<const ChannelBase*> Recorder::channels() const {
  std::vector<const ChannelBase*> out;
  for (const auto& t : topics_) out.push_back(&t->channel());
  return out;
}

}  // namespace swiftlet
