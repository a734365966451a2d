// SPDX-License-Identifier: Apache-2.0
// The MCAP content our recorder writes and our readers return: schemas (jsonschema), channels
// (json messages) and messages, with the ids and timestamps exactly as stored in the file.
#pragma once
#include <cstdint>
#include <map>
#include <string>

namespace swiftlet::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;  // "jsonschema"
  std::string data;
  bool operator==(const Schema&) const = default;
};

struct ChannelInfo {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "json"
  std::map<std::string, std::string> metadata;
  bool operator==(const ChannelInfo&) const = default;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::string data;
  bool operator==(const Message&) const = default;
};

}  // namespace swiftlet::mcap
