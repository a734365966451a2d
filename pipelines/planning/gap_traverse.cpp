// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_traverse.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <nlopt.h>

namespace swiftlet::planning {

// Derivation (A.2–A.4 in the coordinates q_i = ⟨p − p_G, e_i⟩, i = 1, 2, and g_i = ⟨g_Π, e_i⟩):
//   q_1(0) = −l, q_2(0) = −d, q_i(t) = q_i(0) + v_i t + g_i t²/2.
// Reaching the centre at t_c, q_i(t_c) = 0, gives v_i = x_i/t_c − g_i t_c/2 with x = (l, d): A.3b.
// A.4, t_c = sqrt(−2l/g_1), is the condition v_1(t_c) = v_1 + g_1 t_c = 0: the vehicle crosses the
// gap at the apex of its e1 motion, i.e. with velocity along e2, orthogonal to the gap. With
// l = −g_1 t_c²/2 the e1 speed is v_1 = −g_1 t_c. A.4 needs g_1 < 0 for l > 0; flipping e3 flips
// e1 = e2 × e3 without moving Π, so we pick the sign with g_1 ≤ 0 (e1 points "up" in Π and the
// start lies below the centre along e1). For g_1 = 0 (e.g. zero gap roll: e1 horizontal) A.4 is
// 0/0: l = 0 and t_c is free; hence the SQP runs over (d, t_c), which is the same problem as over
// (d, l) wherever g_1 < 0 (l ↔ t_c is a bijection), and stays defined at g_1 = 0.
// Along e2: v_2(0) = d/t_c − g_2 t_c/2, v_2(t_c) = d/t_c + g_2 t_c/2.
//  * g_2 ≥ 0 (e2 horizontal or down, the thesis' case): v_2(t_c) > 0 always. We add v_2(0) ≥ 0,
//    i.e. d ≥ g_2 t_c²/2, so the approach never has to end flying away from the gap.
//  * g_2 < 0 (e2 up, omitted in the thesis): v_2(0) > 0 always, but the e2 speed decays. The
//    vehicle must still cross forward and get d beyond the gap before v_2 vanishes (else it falls
//    back through the opening): v_2(t_c)² ≥ 2|g_2| d. With r = d / (|g_2| t_c²/2) this reads
//    (r − 1)² ≥ 4r, i.e. r ≥ 3 + 2√2: d ≥ (3 + 2√2)/2 · |g_2| t_c².
// Exit: the time τ after t_c to cover d along e2 is the small root of g_2 τ²/2 + v_2(t_c) τ − d = 0,
// τ = 2d / (v_2(t_c) + sqrt(v_2(t_c)² + 2 g_2 d)), valid for either sign of g_2; τ = t_c iff g_2 = 0.

void traverse_plane(const GapPose& gap, const Eigen::Vector3d& g_W, TraverseTrajectory& out) {
  const Eigen::Vector3d x_G = gap.R_G.col(0), y_G = gap.R_G.col(1), z_G = gap.R_G.col(2);
  out.e2 = z_G.normalized();
  // e1 = e2 × (s y_G) = −s x_G; g_1 = −s⟨g, x_G⟩ ≤ 0 needs s = sign⟨g, x_G⟩. On a tie (g_1 = 0) the
  // sign only decides which side of Π is "up"; pick e3 with a non-negative world-z component.
  const double gx = g_W.dot(x_G);
  double s = gx > 0.0 ? 1.0 : -1.0;
  if (std::abs(gx) <= 1e-12 * g_W.norm()) s = y_G.z() >= 0.0 ? 1.0 : -1.0;
  out.e3 = (s * y_G).normalized();
  out.e1 = out.e2.cross(out.e3);
  const double g3 = g_W.dot(out.e3);
  out.a = g_W - g3 * out.e3;  // A.1
  if (std::abs(out.a.dot(out.e1)) <= 1e-12 * g_W.norm()) out.a -= out.a.dot(out.e1) * out.e1;  // exact tie
  out.thrust_mps2 = std::abs(g3);
  // Specific force a − g = −g3 e3; with no thrust (g3 = 0) any ±e3 works, take the upper one.
  out.z_B = (g3 > 0.0 ? -1.0 : 1.0) * out.e3;
  if (g3 == 0.0) out.z_B = out.e3.z() >= 0.0 ? out.e3 : Eigen::Vector3d(-out.e3);
}

bool traverse_initial_conditions(const GapPose& gap, double d, double t_c, TraverseTrajectory& out) {
  const double g1 = out.a.dot(out.e1), g2 = out.a.dot(out.e2);
  out.d = d;
  out.t_c = t_c;
  out.l = -0.5 * g1 * t_c * t_c;                                          // A.4
  out.p0 = gap.p_G - out.l * out.e1 - d * out.e2;                         // A.3a
  out.v0 = (out.l / t_c - 0.5 * g1 * t_c) * out.e1 + (d / t_c - 0.5 * g2 * t_c) * out.e2;  // A.3b
  const double v2c = d / t_c + 0.5 * g2 * t_c;
  const double disc = v2c * v2c + 2.0 * g2 * d;
  if (!(t_c > 0.0) || v2c <= 0.0 || disc < 0.0) return false;
  out.t_exit_s = t_c + 2.0 * d / (v2c + std::sqrt(disc));
  return true;
}

namespace {

struct SqpData {
  double g1, g2, v0_max;
};

double objective(unsigned /*n*/, const double* x, double* grad, void* /*data*/) {
  if (grad) {
    grad[0] = 0.0;
    grad[1] = 1.0;
  }
  return x[1];
}

// ‖v0‖² − v0_max² ≤ 0 with v0 = (−g1 t_c, d/t_c − g2 t_c/2) in (e1, e2).
double speed_constraint(unsigned /*n*/, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const SqpData*>(data);
  const double d = x[0], t = x[1];
  const double w = d / t - 0.5 * p.g2 * t;
  if (grad) {
    grad[0] = 2.0 * w / t;
    grad[1] = 2.0 * p.g1 * p.g1 * t + 2.0 * w * (-d / (t * t) - 0.5 * p.g2);
  }
  return p.g1 * p.g1 * t * t + w * w - p.v0_max * p.v0_max;
}

// Well-posedness of the e2 motion (see the derivation above).
double e2_constraint(unsigned /*n*/, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const SqpData*>(data);
  const double d = x[0], t = x[1];
  if (p.g2 >= 0.0) {  // v_2(0) ≥ 0
    if (grad) {
      grad[0] = -1.0;
      grad[1] = p.g2 * t;
    }
    return 0.5 * p.g2 * t * t - d;
  }
  const double v2c = d / t + 0.5 * p.g2 * t;  // 2|g2| d − v_2(t_c)² ≤ 0
  if (grad) {
    grad[0] = -2.0 * p.g2 - 2.0 * v2c / t;
    grad[1] = -2.0 * v2c * (-d / (t * t) + 0.5 * p.g2);
  }
  return -2.0 * p.g2 * d - v2c * v2c;
}

}  // namespace

TraverseTrajectory plan_traverse(const GapPose& gap, const TraverseParams& params, const Eigen::Vector3d& g_W) {
  TraverseTrajectory out;
  traverse_plane(gap, g_W, out);
  SqpData data{out.a.dot(out.e1), out.a.dot(out.e2), params.v0_max_mps};

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 2);
  if (opt == nullptr) return out;
  const double lb[2] = {params.d_min_m, params.t_c_min_s};
  const double ub[2] = {params.d_max_m, params.t_c_max_s};
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_min_objective(opt, objective, nullptr);
  const double v2 = params.v0_max_mps * params.v0_max_mps;
  nlopt_add_inequality_constraint(opt, speed_constraint, &data, 1e-9 * v2);
  nlopt_add_inequality_constraint(opt, e2_constraint, &data, 1e-9);
  nlopt_set_xtol_rel(opt, params.xtol_rel);
  nlopt_set_maxeval(opt, params.max_eval);
  // Start at d_min with the time a straight flight at half the speed limit would need.
  double x[2] = {params.d_min_m, std::clamp(2.0 * params.d_min_m / params.v0_max_mps, lb[1], ub[1])};
  if (params.d_min_m <= 0.0) x[0] = 0.1 * params.d_max_m;
  double t_c = 0.0;
  const nlopt_result res = nlopt_optimize(opt, x, &t_c);
  nlopt_destroy(opt);
  if (res < 0) return out;

  const bool posed = traverse_initial_conditions(gap, x[0], x[1], out);
  const double c_speed = speed_constraint(2, x, nullptr, &data);
  const double c_e2 = e2_constraint(2, x, nullptr, &data);
  out.ok = posed && c_speed <= 1e-6 * v2 && c_e2 <= 1e-6 && x[0] >= params.d_min_m - 1e-12;
  return out;
}

}  // namespace swiftlet::planning
