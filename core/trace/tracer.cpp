// SPDX-License-Identifier: Apache-2.0
#include "core/trace/tracer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/clock.hpp"

namespace swiftlet::trace {

Tracer::Tracer(size_t events_per_track) : events_per_track_(events_per_track), epoch_ns_(monotonic_now_ns()) {
  if (events_per_track == 0) throw std::invalid_argument("tracer: events_per_track must be positive");
}

uint16_t Tracer::add_track(std::string_view name) {
  if (tracks_.size() >= std::numeric_limits<uint16_t>::max()) throw std::length_error("tracer: too many tracks");
  tracks_.push_back(Track{std::string(name), std::make_unique<TraceBuffer>(events_per_track_)});
  return static_cast<uint16_t>(tracks_.size() - 1);
}

void Tracer::add_terminal_stage(uint16_t name_id) {
  if (!is_terminal(name_id)) terminal_.push_back(name_id);
}

bool Tracer::is_terminal(uint16_t name_id) const {
  return std::find(terminal_.begin(), terminal_.end(), name_id) != terminal_.end();
}

uint64_t Tracer::dropped_total() const {
  uint64_t n = 0;
  for (const Track& t : tracks_) n += t.buffer->dropped();
  return n;
}

}  // namespace swiftlet::trace
