// SPDX-License-Identifier: Apache-2.0
// JSON encoding of the core/msg structs for recording (MCAP "json" channels with a JSON Schema
// each, so Foxglove can plot every field) and decoding for replay. Doubles round-trip exactly
// (shortest round-trip formatting), which replay relies on for bit-identical results.
// Vectors are {"x","y","z"}, quaternions {"w","x","y","z"}, arrays plain lists.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frame_pool.hpp"
#include "core/msg/avoidance_status.hpp"
#include "core/msg/commands.hpp"
#include "core/msg/gap_sighting.hpp"
#include "core/msg/imu_sample.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/msg/range_sample.hpp"
#include "core/msg/reference.hpp"
#include "core/msg/speed_governor_status.hpp"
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
SWIFTLET_DECLARE_CODEC(msg::GapSighting)
SWIFTLET_DECLARE_CODEC(msg::RangeSample)
SWIFTLET_DECLARE_CODEC(msg::AvoidanceStatus)
SWIFTLET_DECLARE_CODEC(msg::SpeedGovernorStatus)
#undef SWIFTLET_DECLARE_CODEC

// Camera frames as foxglove.RawImage (mono8; `data` base64 as Foxglove's JSON encoding of bytes)
// so Foxglove's Image panel shows them, with our header beside the standard fields so a replay
// feeds the detectors exactly the recorded frame (capture stamp, seq, trace id).
struct ImageCodec {
  static const char* schema_name() { return "foxglove.RawImage"; }
  static const std::string& json_schema();
  static nlohmann::json encode(const msg::CameraFrame& frame, const uint8_t* pixels);
  // `frame.slot` is left alone; pixels come out packed (stride = width).
  static bool decode(const nlohmann::json& j, msg::CameraFrame& frame, std::vector<uint8_t>& pixels, std::string& error);
};

// Poses as foxglove.PoseInFrame in frame "world" (W), so Foxglove's 3D panel draws them.
struct PoseInFrameCodec {
  static const char* schema_name() { return "foxglove.PoseInFrame"; }
  static const std::string& json_schema();
  static nlohmann::json encode(const msg::StateEstimate& x);
  // A reference segment as the pose it commands at its start (position, heading).
  static nlohmann::json encode_reference(const msg::ReferenceSegment& seg);
};

// RFC 4648 base64 (written here: no Debian C++ library of ours has it).
std::string base64_encode(const uint8_t* data, size_t n);
bool base64_decode(const std::string& text, std::vector<uint8_t>& out);

}  // namespace swiftlet::codec
