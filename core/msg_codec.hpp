// SPDX-License-Identifier: Apache-2.0
// JSON encoding of the core/msg structs for recording (MCAP "json" channels with a JSON Schema
// each, so Foxglove can plot every field) and decoding for replay. Doubles round-trip exactly
// (shortest round-trip formatting), which replay relies on for bit-identical results.
// Vectors are {"x","y","z"}, quaternions {"w","x","y","z"}, arrays plain lists.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "core/msg/commands.hpp"
#include "core/msg/imu_sample.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/target_detection.hpp"

namespace swiftlet::codec {

// Per message type: its schema name, JSON Schema text, encoder and (checked) decoder.
template <class T>
struct Codec;

#define SWIFTLET_DECLARE_CODEC(T)                                          \
  template <>                                                              \
  struct Codec<T> {                                                        \
    static const char* schema_name();                                      \
    static const std::string& json_schema();                               \
    static nlohmann::json encode(const T& m);                              \
    /* false with a message naming the first missing or mistyped field */ \
    static bool decode(const nlohmann::json& j, T& out, std::string& error); \
  };

SWIFTLET_DECLARE_CODEC(msg::ImuSample)
SWIFTLET_DECLARE_CODEC(msg::PoseMeasurement)
SWIFTLET_DECLARE_CODEC(msg::StateEstimate)
SWIFTLET_DECLARE_CODEC(msg::RateThrustCommand)
SWIFTLET_DECLARE_CODEC(msg::MotorCommand)
SWIFTLET_DECLARE_CODEC(msg::ArmCommand)
SWIFTLET_DECLARE_CODEC(msg::ReferenceSegment)
SWIFTLET_DECLARE_CODEC(msg::MissionStatus)
SWIFTLET_DECLARE_CODEC(msg::TargetDetection)
SWIFTLET_DECLARE_CODEC(msg::RangeSample)
#undef SWIFTLET_DECLARE_CODEC

}  // namespace swiftlet::codec
