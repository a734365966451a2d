// SPDX-License-Identifier: Apache-2.0
// Process-wide interned names for trace events (task and stage names). Process-wide rather than
// per tracer so a task can name its stages in its constructor, before any tracer is attached,
// and an id means the same thing in every tracer. Wiring time only: intern() takes a mutex.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace swiftlet::trace {

// Returns the id of `name`, adding it on first use. Throws std::length_error past 65535 names.
uint16_t intern(std::string_view name);
// The name of an id returned by intern(); "?" for an unknown id.
std::string name_of(uint16_t id);

}  // namespace swiftlet::trace
