// SPDX-License-Identifier: Apache-2.0
#include "core/trace/name_table.hpp"

#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

namespace swiftlet::trace {

namespace {

struct NameTable {
  std::mutex mutex;
  std::deque<std::string> names;  // deque: stable storage for the map's string_view keys
  std::unordered_map<std::string_view, uint16_t> ids;
};

NameTable& table() {
  static NameTable t;
  return t;
}

}  // namespace

uint16_t intern(std::string_view name) {
  NameTable& t = table();
  const std::lock_guard<std::mutex> lock(t.mutex);
  if (const auto it = t.ids.find(name); it != t.ids.end()) return it->second;
  if (t.names.size() >= std::numeric_limits<uint16_t>::max()) throw std::length_error("trace: too many names");
  const auto id = static_cast<uint16_t>(t.names.size());
  t.names.emplace_back(name);
  t.ids.emplace(t.names.back(), id);
  return id;
}

std::string name_of(uint16_t id) {
  NameTable& t = table();
  const std::lock_guard<std::mutex> lock(t.mutex);
  return id < t.names.size() ? t.names[id] : std::string("?");
}

}  // namespace swiftlet::trace
