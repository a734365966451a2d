// SPDX-License-Identifier: Apache-2.0
#include "core/msg_codec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::codec {

using nlohmann::json;

namespace {

// ---- encoding --------------------------------------------------------------------------------
json vec3(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
json quat(const Eigen::Quaterniond& q) { return {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}}; }
json header(const msg::Header& h) {
  return {{"stamp_ns", h.stamp_ns}, {"seq", h.seq}, {"trace_id", h.trace_id}, {"wall_ns", h.wall_ns}};
}
template <size_t N>
json list(const std::array<double, N>& a) {
  return json(std::vector<double>(a.begin(), a.end()));
}

// ---- decoding: each step names the field it failed on ----------------------------------------
class Fields {
 public:
  Fields(const json& j, std::string& error, std::string prefix = "") : j_(j), error_(error), prefix_(std::move(prefix)) {
    if (!j_.is_object()) fail("", "expected an object");
  }
  bool ok() const { return ok_; }

  template <class T>
  void num(const char* key, T& out) {
    const json* v = find(key);
    if (v == nullptr) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (!v->is_boolean()) return fail(key, "expected true/false");
      out = v->get<bool>();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v->is_number()) return fail(key, "expected a number");
      out = v->get<T>();
    } else if constexpr (std::is_unsigned_v<T>) {
      if (!v->is_number_unsigned()) return fail(key, "expected an unsigned integer");
      out = v->get<T>();
    } else {
      if (!v->is_number_integer()) return fail(key, "expected an integer");
      out = v->get<T>();
    }
  }
  void vec3(const char* key, Eigen::Vector3d& out) {
    const json* v = find(key);
    if (v == nullptr) return;
    Fields f(*v, error_, prefix_ + key + ".");
    f.num("x", out.x());
    f.num("y", out.y());
    f.num("z", out.z());
    ok_ = ok_ && f.ok();
  }
  void quat(const char* key, Eigen::Quaterniond& out) {
    const json* v = find(key);
    if (v == nullptr) return;
    Fields f(*v, error_, prefix_ + key + ".");
    f.num("w", out.w());
    f.num("x", out.x());
    f.num("y", out.y());
    f.num("z", out.z());
    ok_ = ok_ && f.ok();
  }
  template <size_t N>
  void list(const char* key, std::array<double, N>& out) {
    const json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_array() || v->size() != N) return fail(key, "expected a list of " + std::to_string(N) + " numbers");
    for (size_t i = 0; i < N; ++i) {
      if (!(*v)[i].is_number()) return fail(key, "expected numbers");
      out[i] = (*v)[i].get<double>();
    }
  }
  void header(msg::Header& h) {
    const json* v = find("header");
    if (v == nullptr) return;
    Fields f(*v, error_, prefix_ + "header.");
    f.num("stamp_ns", h.stamp_ns);
    f.num("seq", h.seq);
    f.num("trace_id", h.trace_id);
    f.num("wall_ns", h.wall_ns);
    ok_ = ok_ && f.ok();
  }
  const json* find(const char* key) {
    if (!ok_) return nullptr;
    const auto it = j_.find(key);
    if (it == j_.end()) {
      fail(key, "missing");
      return nullptr;
    }
    return &*it;
  }

 private:
  void fail(const char* key, const std::string& what) {
    if (ok_) error_ = "field '" + prefix_ + key + "': " + what;
    ok_ = false;
  }
  const json& j_;
  std::string& error_;
  std::string prefix_;
  bool ok_ = true;
};

// ---- JSON Schema fragments -------------------------------------------------------------------
const char* kVec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* kQuat =
    R"({"type":"object","properties":{"w":{"type":"number"},"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* kHeader =
    R"({"type":"object","properties":{"stamp_ns":{"type":"integer"},"seq":{"type":"integer"},"trace_id":{"type":"integer"},"wall_ns":{"type":"integer"}}})";
const char* kNumber = R"({"type":"number"})";
const char* kInteger = R"({"type":"integer"})";
const char* kBool = R"({"type":"boolean"})";
const char* kNumberOrNull = R"({"type":["number","null"]})";
const char* kList4 = R"({"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4})";

std::string schema(const char* title, std::initializer_list<std::pair<const char*, const char*>> props) {
  json p = json::object();
  for (const auto& [name, fragment] : props) p[name] = json::parse(fragment);
  return json{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"title", title},
              {"type", "object"},
              {"properties", p}}
      .dump();
}

}  // namespace

// ---- ImuSample -------------------------------------------------------------------------------
const char* Codec<msg::ImuSample>::schema_name() { return "swiftlet.ImuSample"; }
const std::string& Codec<msg::ImuSample>::json_schema() {
  static const std::string s = schema("ImuSample", {{"header", kHeader}, {"f_B", kVec3}, {"omega_B", kVec3}});
  return s;
}
json Codec<msg::ImuSample>::encode(const msg::ImuSample& m) {
  return {{"header", header(m.header)}, {"f_B", vec3(m.f_B)}, {"omega_B", vec3(m.omega_B)}};
}
bool Codec<msg::ImuSample>::decode(const json& j, msg::ImuSample& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.vec3("f_B", m.f_B);
  f.vec3("omega_B", m.omega_B);
  return f.ok();
}

// ---- PoseMeasurement -------------------------------------------------------------------------
const char* Codec<msg::PoseMeasurement>::schema_name() { return "swiftlet.PoseMeasurement"; }
const std::string& Codec<msg::PoseMeasurement>::json_schema() {
  static const std::string s = schema("PoseMeasurement", {{"header", kHeader}, {"p_WB", kVec3}, {"q_WB", kQuat},
                                                          {"sigma_p_m", kNumber}, {"sigma_q_rad", kNumber},
                                                          {"has_attitude", kBool}});
  return s;
}
json Codec<msg::PoseMeasurement>::encode(const msg::PoseMeasurement& m) {
  return {{"header", header(m.header)}, {"p_WB", vec3(m.p_WB)},          {"q_WB", quat(m.q_WB)},
          {"sigma_p_m", m.sigma_p_m},   {"sigma_q_rad", m.sigma_q_rad}, {"has_attitude", m.has_attitude}};
}
bool Codec<msg::PoseMeasurement>::decode(const json& j, msg::PoseMeasurement& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.vec3("p_WB", m.p_WB);
  f.quat("q_WB", m.q_WB);
  f.num("sigma_p_m", m.sigma_p_m);
  f.num("sigma_q_rad", m.sigma_q_rad);
  f.num("has_attitude", m.has_attitude);
  return f.ok();
}

// ---- StateEstimate ---------------------------------------------------------------------------
const char* Codec<msg::StateEstimate>::schema_name() { return "swiftlet.StateEstimate"; }
const std::string& Codec<msg::StateEstimate>::json_schema() {
  static const std::string s =
      schema("StateEstimate", {{"header", kHeader}, {"p_WB", kVec3}, {"v_WB", kVec3}, {"q_WB", kQuat},
                               {"omega_B", kVec3}, {"b_a", kVec3}, {"b_g", kVec3}, {"sigma_p", kVec3}, {"valid", kBool}});
  return s;
}
json Codec<msg::StateEstimate>::encode(const msg::StateEstimate& m) {
  return {{"header", header(m.header)}, {"p_WB", vec3(m.p_WB)}, {"v_WB", vec3(m.v_WB)},
          {"q_WB", quat(m.q_WB)},       {"omega_B", vec3(m.omega_B)}, {"b_a", vec3(m.b_a)},
          {"b_g", vec3(m.b_g)},         {"sigma_p", vec3(m.sigma_p)}, {"valid", m.valid}};
}
bool Codec<msg::StateEstimate>::decode(const json& j, msg::StateEstimate& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.vec3("p_WB", m.p_WB);
  f.vec3("v_WB", m.v_WB);
  f.quat("q_WB", m.q_WB);
  f.vec3("omega_B", m.omega_B);
  f.vec3("b_a", m.b_a);
  f.vec3("b_g", m.b_g);
  f.vec3("sigma_p", m.sigma_p);
  f.num("valid", m.valid);
  return f.ok();
}

// ---- RateThrustCommand -----------------------------------------------------------------------
const char* Codec<msg::RateThrustCommand>::schema_name() { return "swiftlet.RateThrustCommand"; }
const std::string& Codec<msg::RateThrustCommand>::json_schema() {
  static const std::string s = schema("RateThrustCommand", {{"header", kHeader}, {"c_mps2", kNumber},
                                                            {"omega_B_des", kVec3}, {"omega_dot_B_des", kVec3},
                                                            {"armed", kBool}});
  return s;
}
json Codec<msg::RateThrustCommand>::encode(const msg::RateThrustCommand& m) {
  return {{"header", header(m.header)},
          {"c_mps2", m.c_mps2},
          {"omega_B_des", vec3(m.omega_B_des)},
          {"omega_dot_B_des", vec3(m.omega_dot_B_des)},
          {"armed", m.armed}};
}
bool Codec<msg::RateThrustCommand>::decode(const json& j, msg::RateThrustCommand& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.num("c_mps2", m.c_mps2);
  f.vec3("omega_B_des", m.omega_B_des);
  f.vec3("omega_dot_B_des", m.omega_dot_B_des);
  f.num("armed", m.armed);
  return f.ok();
}

// ---- MotorCommand ----------------------------------------------------------------------------
const char* Codec<msg::MotorCommand>::schema_name() { return "swiftlet.MotorCommand"; }
const std::string& Codec<msg::MotorCommand>::json_schema() {
  static const std::string s = schema("MotorCommand", {{"header", kHeader}, {"f_des_N", kList4}, {"armed", kBool}});
  return s;
}
json Codec<msg::MotorCommand>::encode(const msg::MotorCommand& m) {
  return {{"header", header(m.header)}, {"f_des_N", list(m.f_des_N)}, {"armed", m.armed}};
}
bool Codec<msg::MotorCommand>::decode(const json& j, msg::MotorCommand& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.list("f_des_N", m.f_des_N);
  f.num("armed", m.armed);
  return f.ok();
}

// ---- ArmCommand ------------------------------------------------------------------------------
const char* Codec<msg::ArmCommand>::schema_name() { return "swiftlet.ArmCommand"; }
const std::string& Codec<msg::ArmCommand>::json_schema() {
  static const std::string s = schema("ArmCommand", {{"header", kHeader}, {"theta_rad", kList4}});
  return s;
}
json Codec<msg::ArmCommand>::encode(const msg::ArmCommand& m) {
  return {{"header", header(m.header)}, {"theta_rad", list(m.theta_rad)}};
}
bool Codec<msg::ArmCommand>::decode(const json& j, msg::ArmCommand& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.list("theta_rad", m.theta_rad);
  return f.ok();
}

// ---- ReferenceSegment ------------------------------------------------------------------------
const char* Codec<msg::ReferenceSegment>::schema_name() { return "swiftlet.ReferenceSegment"; }
const std::string& Codec<msg::ReferenceSegment>::json_schema() {
  static const std::string s = schema(
      "ReferenceSegment",
      {{"header", kHeader}, {"t0_ns", kInteger}, {"duration_s", kNumber},
       {"coeffs", R"({"type":"object","description":"p(t) = sum_k c_k t^k per axis, k = 0..5","properties":{"x":{"type":"array","items":{"type":"number"}},"y":{"type":"array","items":{"type":"number"}},"z":{"type":"array","items":{"type":"number"}}}})"},
       {"yaw0_rad", kNumber}, {"yaw1_rad", kNumber}, {"armed", kBool}, {"poi_W", kVec3}, {"has_poi", kBool},
       {"heading_free", kBool}});
  return s;
}
json Codec<msg::ReferenceSegment>::encode(const msg::ReferenceSegment& m) {
  json c = json::object();
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> row(6);
    for (int k = 0; k < 6; ++k) row[static_cast<size_t>(k)] = m.coeffs(a, k);
    c[axes[a]] = row;
  }
  return {{"header", header(m.header)}, {"t0_ns", m.t0_ns},       {"duration_s", m.duration_s}, {"coeffs", c},
          {"yaw0_rad", m.yaw0_rad},     {"yaw1_rad", m.yaw1_rad}, {"armed", m.armed},
          {"poi_W", vec3(m.poi_W)},      {"has_poi", m.has_poi},   {"heading_free", m.heading_free}};
}
bool Codec<msg::ReferenceSegment>::decode(const json& j, msg::ReferenceSegment& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.num("t0_ns", m.t0_ns);
  f.num("duration_s", m.duration_s);
  if (const json* c = f.find("coeffs")) {
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const auto it = c->is_object() ? c->find(axes[a]) : c->end();
      if (it == c->end() || !it->is_array() || it->size() != 6) {
        error = std::string("field 'coeffs.") + axes[a] + "': expected a list of 6 numbers";
        return false;
      }
      for (size_t k = 0; k < 6; ++k) {
        if (!(*it)[k].is_number()) {
          error = std::string("field 'coeffs.") + axes[a] + "': expected numbers";
          return false;
        }
        m.coeffs(a, static_cast<int>(k)) = (*it)[k].get<double>();
      }
    }
  }
  f.num("yaw0_rad", m.yaw0_rad);
  f.num("yaw1_rad", m.yaw1_rad);
  f.num("armed", m.armed);
  f.vec3("poi_W", m.poi_W);
  f.num("has_poi", m.has_poi);
  f.num("heading_free", m.heading_free);
  return f.ok();
}

// ---- MissionStatus ---------------------------------------------------------------------------
const char* Codec<msg::MissionStatus>::schema_name() { return "swiftlet.MissionStatus"; }
const std::string& Codec<msg::MissionStatus>::json_schema() {
  static const std::string s = schema(
      "MissionStatus",
      {{"header", kHeader}, {"mode", R"({"type":"string"})"}, {"mode_id", kInteger}, {"done", kBool}});
  return s;
}
json Codec<msg::MissionStatus>::encode(const msg::MissionStatus& m) {
  return {{"header", header(m.header)},
          {"mode", msg::to_string(m.mode)},
          {"mode_id", static_cast<int>(m.mode)},
          {"done", m.done}};
}
bool Codec<msg::MissionStatus>::decode(const json& j, msg::MissionStatus& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  int mode = 0;
  f.num("mode_id", mode);
  f.num("done", m.done);
  if (f.ok() && (mode < 0 || mode > static_cast<int>(msg::MissionMode::kLast))) {
    error = "field 'mode_id': unknown mode " + std::to_string(mode);
    return false;
  }
  m.mode = static_cast<msg::MissionMode>(mode);
  return f.ok();
}

// ---- TargetDetection -------------------------------------------------------------------------
const char* Codec<msg::TargetDetection>::schema_name() { return "swiftlet.TargetDetection"; }
const std::string& Codec<msg::TargetDetection>::json_schema() {
  static const std::string s =
      schema("TargetDetection", {{"header", kHeader}, {"p_W", kVec3}, {"distance_m", kNumber},
                                 {"reprojection_px", kNumber}, {"id", kInteger}});
  return s;
}
json Codec<msg::TargetDetection>::encode(const msg::TargetDetection& m) {
  return {{"header", header(m.header)}, {"p_W", vec3(m.p_W)}, {"distance_m", m.distance_m},
          {"reprojection_px", m.reprojection_px}, {"id", m.id}};
}
bool Codec<msg::TargetDetection>::decode(const json& j, msg::TargetDetection& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.vec3("p_W", m.p_W);
  f.num("distance_m", m.distance_m);
  f.num("reprojection_px", m.reprojection_px);
  f.num("id", m.id);
  return f.ok();
}

// ---- GapSighting ----------------------------------------------------------------------------
const char* Codec<msg::GapSighting>::schema_name() { return "swiftlet.GapSighting"; }
const std::string& Codec<msg::GapSighting>::json_schema() {
  static const std::string s =
      schema("GapSighting", {{"header", kHeader}, {"center_W", kVec3}, {"q_WG", kQuat}, {"width_m", kNumber},
                             {"height_m", kNumber}, {"distance_m", kNumber}, {"reprojection_px", kNumber}});
  return s;
}
json Codec<msg::GapSighting>::encode(const msg::GapSighting& m) {
  return {{"header", header(m.header)},   {"center_W", vec3(m.center_W)}, {"q_WG", quat(m.q_WG)},
          {"width_m", m.width_m},         {"height_m", m.height_m},       {"distance_m", m.distance_m},
          {"reprojection_px", m.reprojection_px}};
}
bool Codec<msg::GapSighting>::decode(const json& j, msg::GapSighting& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.vec3("center_W", m.center_W);
  f.quat("q_WG", m.q_WG);
  f.num("width_m", m.width_m);
  f.num("height_m", m.height_m);
  f.num("distance_m", m.distance_m);
  f.num("reprojection_px", m.reprojection_px);
  return f.ok();
}

// ---- RangeSample -----------------------------------------------------------------------------
const char* Codec<msg::RangeSample>::schema_name() { return "swiftlet.RangeSample"; }
const std::string& Codec<msg::RangeSample>::json_schema() {
  static const std::string s = schema("RangeSample", {{"header", kHeader}, {"range_m", kNumber}, {"valid", kBool}});
  return s;
}
json Codec<msg::RangeSample>::encode(const msg::RangeSample& m) {
  return {{"header", header(m.header)}, {"range_m", m.range_m}, {"valid", m.valid}};
}
bool Codec<msg::RangeSample>::decode(const json& j, msg::RangeSample& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.num("range_m", m.range_m);
  f.num("valid", m.valid);
  return f.ok();
}

// ---- AvoidanceStatus -------------------------------------------------------------------------
const char* Codec<msg::AvoidanceStatus>::schema_name() { return "swiftlet.AvoidanceStatus"; }
const std::string& Codec<msg::AvoidanceStatus>::json_schema() {
  static const std::string s =
      schema("AvoidanceStatus", {{"header", kHeader}, {"active", kBool}, {"tracks", kInteger}, {"min_eta_m", kNumber},
                                 {"max_force_mps", kNumber}, {"v_cmd_W", kVec3}, {"perception_latency_ns", kInteger}});
  return s;
}
json Codec<msg::AvoidanceStatus>::encode(const msg::AvoidanceStatus& m) {
  return {{"header", header(m.header)}, {"active", m.active},        {"tracks", m.tracks},
          {"min_eta_m", m.min_eta_m},   {"max_force_mps", m.max_force_mps}, {"v_cmd_W", vec3(m.v_cmd_W)},
          {"perception_latency_ns", m.perception_latency_ns}};
}
bool Codec<msg::AvoidanceStatus>::decode(const json& j, msg::AvoidanceStatus& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.num("active", m.active);
  f.num("tracks", m.tracks);
  f.num("min_eta_m", m.min_eta_m);
  f.num("max_force_mps", m.max_force_mps);
  f.vec3("v_cmd_W", m.v_cmd_W);
  if (j.is_object() && j.contains("perception_latency_ns")) f.num("perception_latency_ns", m.perception_latency_ns);  // newer logs
  return f.ok();
}

// ---- SpeedGovernorStatus ---------------------------------------------------------------------
const char* Codec<msg::SpeedGovernorStatus>::schema_name() { return "swiftlet.SpeedGovernorStatus"; }
const std::string& Codec<msg::SpeedGovernorStatus>::json_schema() {
  static const std::string s = schema("SpeedGovernorStatus",
                                      {{"header", kHeader}, {"samples", kInteger}, {"latency_q_s", kNumber},
                                       {"tau_s", kNumber}, {"v_bar_mps", kNumberOrNull}, {"cap_mps", kNumberOrNull}});
  return s;
}
namespace {
json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
}  // namespace
json Codec<msg::SpeedGovernorStatus>::encode(const msg::SpeedGovernorStatus& m) {
  return {{"header", header(m.header)}, {"samples", m.samples}, {"latency_q_s", m.latency_q_s}, {"tau_s", m.tau_s},
          {"v_bar_mps", finite_or_null(m.v_bar_mps)}, {"cap_mps", finite_or_null(m.cap_mps)}};
}
bool Codec<msg::SpeedGovernorStatus>::decode(const json& j, msg::SpeedGovernorStatus& m, std::string& error) {
  Fields f(j, error);
  f.header(m.header);
  f.num("samples", m.samples);
  f.num("latency_q_s", m.latency_q_s);
  f.num("tau_s", m.tau_s);
  for (auto [key, out] : {std::pair{"v_bar_mps", &m.v_bar_mps}, std::pair{"cap_mps", &m.cap_mps}}) {
    if (j.is_object() && j.contains(key) && j[key].is_null()) {
      *out = std::numeric_limits<double>::infinity();
    } else {
      f.num(key, *out);
    }
  }
  return f.ok();
}

// ---- Camera frames (foxglove.RawImage) -------------------------------------------------------
namespace {
// Foxglove's time: {sec, nsec} since the epoch of the run's clock (negative clamps to 0).
json foxglove_time(int64_t t_ns) {
  const int64_t t = std::max<int64_t>(t_ns, 0);
  return {{"sec", t / kNsPerS}, {"nsec", t % kNsPerS}};
}
constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}  // namespace

std::string base64_encode(const uint8_t* data, size_t n) {
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8) | data[i + 2];
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += kBase64[v & 63];
  }
  if (i < n) {
    const uint32_t v = (uint32_t{data[i]} << 16) | (i + 1 < n ? uint32_t{data[i + 1]} << 8 : 0);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += i + 1 < n ? kBase64[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

bool base64_decode(const std::string& text, std::vector<uint8_t>& out) {
  if (text.size() % 4 != 0) return false;
  std::array<int8_t, 256> value;
  value.fill(-1);
  for (int k = 0; k < 64; ++k) value[static_cast<uint8_t>(kBase64[k])] = static_cast<int8_t>(k);
  out.clear();
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    const int pad = last ? (text[i + 3] == '=') + (text[i + 2] == '=') : 0;
    uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      if (c == '=' && static_cast<int>(k) >= 4 - pad) {
        v <<= 6;
        continue;
      }
      const int8_t d = value[static_cast<uint8_t>(c)];
      if (d < 0) return false;
      v = (v << 6) | static_cast<uint32_t>(d);
    }
    out.push_back(static_cast<uint8_t>(v >> 16));
    if (pad < 2) out.push_back(static_cast<uint8_t>(v >> 8));
    if (pad < 1) out.push_back(static_cast<uint8_t>(v));
  }
  return true;
}

const std::string& ImageCodec::json_schema() {
  static const std::string s = [] {
    json j = json::parse(schema("RawImage", {{"header", kHeader},
                                             {"frame_id", R"({"type":"string"})"},
                                             {"width", kInteger},
                                             {"height", kInteger},
                                             {"encoding", R"({"type":"string"})"},
                                             {"step", kInteger},
                                             {"data", R"({"type":"string","contentEncoding":"base64"})"}}));
    j["properties"]["timestamp"] = json::parse(
        R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0}}})");
    return j.dump();
  }();
  return s;
}

json ImageCodec::encode(const msg::CameraFrame& f, const uint8_t* pixels) {
  std::string data;
  if (f.stride == f.width) {
    data = base64_encode(pixels, static_cast<size_t>(f.width) * static_cast<size_t>(f.height));
  } else {
    std::vector<uint8_t> packed(static_cast<size_t>(f.width) * static_cast<size_t>(f.height));
    for (int r = 0; r < f.height; ++r) {
      std::copy_n(pixels + static_cast<size_t>(r) * static_cast<size_t>(f.stride), f.width,
                  packed.begin() + static_cast<std::ptrdiff_t>(r) * f.width);
    }
    data = base64_encode(packed.data(), packed.size());
  }
  return {{"timestamp", foxglove_time(f.header.stamp_ns)},
          {"frame_id", "camera"},
          {"width", f.width},
          {"height", f.height},
          {"encoding", "mono8"},
          {"step", f.width},
          {"data", std::move(data)},
          {"header", header(f.header)}};
}

bool ImageCodec::decode(const json& j, msg::CameraFrame& frame, std::vector<uint8_t>& pixels, std::string& error) {
  Fields f(j, error);
  f.header(frame.header);
  f.num("width", frame.width);
  f.num("height", frame.height);
  int32_t step = 0;
  f.num("step", step);
  if (!f.ok()) return false;
  if (!j.contains("encoding") || j["encoding"] != "mono8") {
    error = "field 'encoding': expected \"mono8\"";
    return false;
  }
  if (frame.width <= 0 || frame.height <= 0 || frame.width > 8192 || frame.height > 8192 || step != frame.width) {
    error = "field 'width'/'height'/'step': expected a packed image of 1..8192 pixels a side";
    return false;
  }
  if (!j.contains("data") || !j["data"].is_string() || !base64_decode(j["data"].get<std::string>(), pixels)) {
    error = "field 'data': expected base64 text";
    return false;
  }
  if (pixels.size() != static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height)) {
    error = "field 'data': " + std::to_string(pixels.size()) + " bytes for a " + std::to_string(frame.width) + "x" +
            std::to_string(frame.height) + " image";
    return false;
  }
  frame.stride = frame.width;
  return true;
}

const std::string& PoseInFrameCodec::json_schema() {
  static const std::string s = [] {
    json j = json::parse(schema("PoseInFrame", {{"frame_id", R"({"type":"string"})"}}));
    j["properties"]["timestamp"] = json::parse(
        R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0}}})");
    j["properties"]["pose"] = json::parse(std::string(R"({"type":"object","properties":{"position":)") + kVec3 +
                                          R"(,"orientation":)" + kQuat + "}}");
    return j.dump();
  }();
  return s;
}

json PoseInFrameCodec::encode_reference(const msg::ReferenceSegment& seg) {
  const msg::ReferenceState r = msg::sample(seg, seg.t0_ns);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(r.yaw_rad, Eigen::Vector3d::UnitZ()));
  return {{"timestamp", foxglove_time(seg.t0_ns)},
          {"frame_id", "world"},
          {"pose", {{"position", vec3(r.p_W)}, {"orientation", quat(q)}}}};
}

json PoseInFrameCodec::encode(const msg::StateEstimate& x) {
  return {{"timestamp", foxglove_time(x.header.stamp_ns)},
          {"frame_id", "world"},
          {"pose", {{"position", vec3(x.p_WB)}, {"orientation", quat(x.q_WB)}}}};
}

}  // namespace swiftlet::codec
