// SPDX-License-Identifier: Apache-2.0
// The landing platform's ground vehicle (App. F.2.3, F.3.2): a non-holonomic vehicle (F.2:
// p' = v_t [cos θ, sin θ], θ' = u_1, v_t' = u_2 = 0) moving at constant speed along a line, a
// circle or a figure-eight (two tangent circles flown in opposite senses, so θ' = ±v/r). The pad
// (150 × 150 cm, F.3.4) sits on top at pad_height_m. Closed form in time: no integration error,
// and the same seed-free trajectory in every run.
#pragma once
#include <cstdint>

#include <Eigen/Core>

namespace swiftlet::sim {

struct PlatformParams {
  enum class Path { Line, Circle, Figure8 };
  Path path = Path::Line;
  double speed_mps = 1.2;
  Eigen::Vector3d start_W = Eigen::Vector3d(4.0, 0.0, 0.0);  // ground point under the pad centre at t = 0
  double heading_deg = 90.0;        // initial direction of travel
  double radius_m = 6.0;            // circle, and each lobe of the figure-eight
  double pad_height_m = 0.4;        // pad surface above the ground (its size: the `pad` section)
  // Monte-Carlo spread, drawn once per run from the seed (randomized()): the start moves
  // uniformly within a disc of this radius and the heading by up to ± this angle.
  double start_jitter_m = 0.0;
  double heading_jitter_deg = 0.0;

  template <class V> void visit(V& v) {
    v.choice("path", path, {{"line", Path::Line}, {"circle", Path::Circle}, {"figure8", Path::Figure8}},
             "line | circle | figure8");
    v.num("speed_mps", speed_mps, 0.0, 10.0, "constant platform speed v_t, m/s (thesis: up to 4.2)");
    v.num("start_W", start_W, -1e4, 1e4, "ground point under the pad centre at t = 0, m");
    v.num("heading_deg", heading_deg, -360.0, 360.0, "initial direction of travel from world x, deg");
    v.num("radius_m", radius_m, 0.5, 1e3, "circle radius and figure-eight lobe radius, m");
    v.num("pad_height_m", pad_height_m, 0.0, 5.0, "pad surface height above the ground, m");
    v.num("start_jitter_m", start_jitter_m, 0.0, 1e3, "radius of the seeded random start offset, m");
    v.num("heading_jitter_deg", heading_jitter_deg, 0.0, 180.0, "seeded random heading offset bound, deg");
  }
};

const char* to_string(PlatformParams::Path path);

// The run's platform: start and heading drawn from the seed within the jitter bounds (the same
// seed gives the same platform on every machine: plain 53-bit uniforms from mt19937_64), jitter
// zeroed so the result is the path actually driven.
PlatformParams randomized(const PlatformParams& params, uint64_t seed);

struct PlatformState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // pad centre (surface)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double theta_rad = 0.0;                          // heading θ of F.2
  double omega_radps = 0.0;                        // θ' = u_1
};

class PlatformPath {
 public:
  explicit PlatformPath(const PlatformParams& params) : params_(params) {}
  PlatformState at(double t_s) const;
  const PlatformParams& params() const { return params_; }

 private:
  PlatformParams params_;
};

}  // namespace swiftlet::sim
