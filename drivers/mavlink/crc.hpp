// SPDX-License-Identifier: Apache-2.0
// MAVLink's checksum: CRC-16/MCRF4XX (the "X.25" of the MAVLink docs: init 0xFFFF, reflected
// polynomial 0x1021, no final XOR), over header bytes 1..9 and the payload, then the message's
// CRC_EXTRA byte; the same function hashes a message's field list into CRC_EXTRA itself.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>

namespace swiftlet::drivers::mavlink {

inline constexpr uint16_t kCrcInit = 0xFFFF;

constexpr uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  uint8_t t = static_cast<uint8_t>(byte ^ (crc & 0xFF));
  t = static_cast<uint8_t>(t ^ (t << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}

constexpr uint16_t crc_accumulate(std::span<const uint8_t> bytes, uint16_t crc) {
  for (const uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

constexpr uint16_t crc_accumulate(std::string_view text, uint16_t crc) {
  for (const char c : text) crc = crc_accumulate(static_cast<uint8_t>(c), crc);
  return crc;
}

}  // namespace swiftlet::drivers::mavlink
