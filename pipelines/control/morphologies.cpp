// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morphologies.hpp"

#include <charconv>
#include <numbers>
#include <random>

#include <Eigen/LU>

#include "core/msg/gravity.hpp"
#include "pipelines/control/morphology_model.hpp"

namespace swiftlet::control {

const std::array<NamedMorphology, 4>& thesis_morphologies() {
  constexpr double kPi = std::numbers::pi;
  static const std::array<NamedMorphology, 4> kAll = {{
      {"X", {kPi / 4, kPi / 4, kPi / 4, kPi / 4}},
      {"T", {kPi / 2, 0.0, 0.0, kPi / 2}},
      {"H", {0.0, kPi / 2, 0.0, kPi / 2}},
      {"O", {kPi, kPi, kPi, kPi}},
  }};
  return kAll;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool hover_fits(const msg::VehicleDescription& v, const std::array<double, 4>& theta, double margin) {
  const MorphologyModel m = compute_morphology(v, theta);
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(m.allocation);
  if (!lu.isInvertible()) return false;
  const Eigen::Vector4d f = lu.solve(Eigen::Vector4d(m.mass_kg * kGravity_mps2, 0.0, 0.0, 0.0));
  return (f.array() >= v.f_min_N).all() && (f.array() <= margin * v.f_max_N).all();
}

}  // namespace

bool parse_morphology(std::string_view text, const msg::VehicleDescription& v, MorphologySpec& out, std::string& error) {
  out = MorphologySpec{};
  out.text = std::string(trim(text));
  if (out.text == "random") {
    out.random = true;
    return true;
  }
  for (const NamedMorphology& m : thesis_morphologies()) {
    if (out.text == m.name) {
      out.theta_rad = m.theta_rad;
      return true;
    }
  }
  std::string_view rest = out.text;
  for (size_t i = 0; i < 4; ++i) {
    const size_t comma = rest.find(',');
    if ((i < 3) != (comma != std::string_view::npos)) {
      error = "expected X, H, O, T, random or four angles in degrees 'a1,a2,a3,a4', got '" + out.text + "'";
      return false;
    }
    const std::string_view item = trim(rest.substr(0, comma));
    double deg = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), deg);
    if (item.empty() || ec != std::errc{} || end != item.data() + item.size()) {
      error = "arm angle " + std::to_string(i + 1) + " '" + std::string(item) + "' is not a number (degrees)";
      return false;
    }
    out.theta_rad[i] = deg * std::numbers::pi / 180.0;
    if (out.theta_rad[i] < v.theta_min_rad - 1e-9 || out.theta_rad[i] > v.theta_max_rad + 1e-9) {
      error = "arm angle " + std::to_string(i + 1) + " = " + std::string(item) + " deg is outside the servo range [" +
              std::to_string(v.theta_min_rad * 180.0 / std::numbers::pi) + ", " +
              std::to_string(v.theta_max_rad * 180.0 / std::numbers::pi) + "] deg of vehicle '" + v.name + "'";
      return false;
    }
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return true;
}

std::optional<std::array<double, 4>> random_morphology(const msg::VehicleDescription& v, uint64_t seed,
                                                       double hover_margin) {
  std::mt19937_64 rng(seed ^ 0x6d6f727068ULL);  // "morph": a stream of its own
  std::uniform_real_distribution<double> u(v.theta_min_rad, v.theta_max_rad);
  for (int k = 0; k < 1000; ++k) {
    const std::array<double, 4> theta{u(rng), u(rng), u(rng), u(rng)};
    if (hover_fits(v, theta, hover_margin)) return theta;
  }
  return std::nullopt;
}

std::string format_morphology_deg(const std::array<double, 4>& theta_rad) {
  std::string out;
  for (size_t i = 0; i < 4; ++i) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, theta_rad[i] * 180.0 / std::numbers::pi);
    if (i > 0) out += ',';
    out.append(buf, ec == std::errc{} ? end : buf);
  }
  return out;
}

std::optional<std::array<double, 4>> resolve_morphology(const MorphologySpec& spec, const msg::VehicleDescription& v,
                                                        uint64_t seed) {
  if (spec.random) return random_morphology(v, seed);
  return spec.theta_rad;
}

}  // namespace swiftlet::control
