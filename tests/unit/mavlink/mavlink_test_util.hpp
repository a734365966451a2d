// SPDX-License-Identifier: Apache-2.0
// Helpers of the MAVLink tests: every message type in one list, random field values, hex, and
// fields as JSON keyed by the XML's names (what the node-mavlink peer reads and writes).
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"

namespace swiftlet::drivers::mavlink::test {

using AllMessages = std::tuple<Heartbeat, SetMode, Attitude, LocalPositionNed, CommandLong, CommandAck, SetAttitudeTarget,
                               AttitudeTarget, HighresImu, Timesync, DistanceSensor, StatusText, Odometry>;

template <class F> void for_each_message(F&& f) {
  std::apply([&](auto... m) { (f(m), ...); }, AllMessages{});
}

// Random values; floats finite, text printable and NUL-terminated early sometimes.
struct RandomFill {
  std::mt19937_64& rng;
  void extensions() {}
  template <class T> void scalar(T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      v = static_cast<T>(std::uniform_real_distribution<double>(-100.0, 100.0)(rng));
    } else if constexpr (std::is_same_v<T, char>) {
      v = static_cast<char>('a' + rng() % 26);
    } else {
      v = static_cast<T>(rng());
    }
  }
  template <class T> void operator()(std::string_view, T& v) { scalar(v); }
  template <class T, size_t N> void operator()(std::string_view, std::array<T, N>& a) {
    for (auto& x : a) scalar(x);
    if constexpr (std::is_same_v<T, char>) {
      const size_t end = rng() % (N + 1);
      for (size_t i = end; i < N; ++i) a[i] = 0;
    }
  }
};

template <class M> M random_message(std::mt19937_64& rng) {
  M m{};
  RandomFill fill{rng};
  M::visit(m, fill);
  return m;
}

struct ToJson {
  nlohmann::json& out;
  void extensions() {}
  template <class T> static nlohmann::json value(const T& v) {
    if constexpr (sizeof(T) == 8 && std::is_integral_v<T>) return std::to_string(v);
    else return v;
  }
  template <class T> void operator()(std::string_view name, const T& v) { out[std::string(name)] = value(v); }
  template <class T, size_t N> void operator()(std::string_view name, const std::array<T, N>& a) {
    if constexpr (std::is_same_v<T, char>) {
      size_t n = 0;
      while (n < N && a[n] != 0) ++n;
      out[std::string(name)] = std::string(a.data(), n);
    } else {
      nlohmann::json arr = nlohmann::json::array();
      for (const T& x : a) arr.push_back(value(x));
      out[std::string(name)] = arr;
    }
  }
};

struct FromJson {
  const nlohmann::json& in;
  void extensions() {}
  template <class T> static void value(const nlohmann::json& j, T& v) {
    if constexpr (sizeof(T) == 8 && std::is_integral_v<T>) {
      v = static_cast<T>(std::is_signed_v<T> ? std::stoll(j.get<std::string>()) : std::stoull(j.get<std::string>()));
    } else {
      v = j.get<T>();
    }
  }
  template <class T> void operator()(std::string_view name, T& v) { value(in.at(std::string(name)), v); }
  template <class T, size_t N> void operator()(std::string_view name, std::array<T, N>& a) {
    const nlohmann::json& j = in.at(std::string(name));
    if constexpr (std::is_same_v<T, char>) {
      const std::string s = j.get<std::string>();
      a.fill(0);
      for (size_t i = 0; i < std::min(N, s.size()); ++i) a[i] = s[i];
    } else {
      for (size_t i = 0; i < N; ++i) value(j.at(i), a[i]);
    }
  }
};

template <class M> nlohmann::json fields_json(const M& m) {
  nlohmann::json j = nlohmann::json::object();
  ToJson v{j};
  M::visit(m, v);
  return j;
}

template <class M> M from_fields_json(const nlohmann::json& j) {
  M m{};
  FromJson v{j};
  M::visit(m, v);
  return m;
}

// Equal as MAVLink sees them: the same payload bytes.
template <class M> bool same_payload(const M& a, const M& b) {
  std::array<uint8_t, kMaxPayload> pa{}, pb{};
  const size_t na = encode_payload(a, std::span<uint8_t, kMaxPayload>(pa));
  const size_t nb = encode_payload(b, std::span<uint8_t, kMaxPayload>(pb));
  return na == nb && pa == pb;
}

inline std::string to_hex(std::span<const uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (const uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

inline std::vector<uint8_t> from_hex(const std::string& hex) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

inline std::vector<uint8_t> serialized(const Frame& f, Signer* signer = nullptr, int64_t unix_ns = 0) {
  std::array<uint8_t, kMaxFrame> buf{};
  const size_t n = serialize(f, std::span<uint8_t, kMaxFrame>(buf), signer, unix_ns);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

}  // namespace swiftlet::drivers::mavlink::test
