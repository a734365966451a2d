// SPDX-License-Identifier: Apache-2.0
// The messages this codec knows, by id: what a parser needs to check a frame (CRC_EXTRA) and
// what a receiver accepts (any length up to the maximum; zero-filled). All computed at compile
// time from the field lists in messages.hpp.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>

#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/wire.hpp"

namespace swiftlet::drivers::mavlink {

struct MessageInfo {
  uint32_t id = 0;
  std::string_view name;
  uint8_t crc_extra = 0;
  uint8_t min_length = 0;  // base fields
  uint8_t max_length = 0;  // with extensions
};

template <class M> constexpr MessageInfo info_of() {
  return {M::kId, M::kName, crc_extra<M>(), static_cast<uint8_t>(min_length<M>()), static_cast<uint8_t>(max_length<M>())};
}

inline constexpr std::array kMessages{
    info_of<Heartbeat>(),   info_of<SetMode>(),          info_of<Attitude>(),       info_of<LocalPositionNed>(),
    info_of<CommandLong>(), info_of<CommandAck>(),       info_of<SetAttitudeTarget>(), info_of<AttitudeTarget>(),
    info_of<HighresImu>(),  info_of<Timesync>(),         info_of<DistanceSensor>(), info_of<StatusText>(),
    info_of<Odometry>(),
};

constexpr const MessageInfo* find_message(uint32_t id) {
  for (const MessageInfo& m : kMessages) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

}  // namespace swiftlet::drivers::mavlink
