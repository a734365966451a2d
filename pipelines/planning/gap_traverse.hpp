// SPDX-License-Identifier: Apache-2.0
// Ballistic traverse through an inclined gap (thesis A.2.1–A.2.2): the plane Π orthogonal to the
// gap along its long side, the in-plane gravity g_Π (A.1), the initial conditions (A.3, A.4; also
// for g_Π,2 < 0 and g_Π,1 = 0, which the thesis omits), the trajectory (A.5) and the SQP of (A.6)
// (NLopt SLSQP, analytic gradients). Called once per gap-pose estimate, not in a fixed-rate loop:
// NLopt allocates internally.
#pragma once
#include <Eigen/Core>

#include "core/msg/gravity.hpp"

namespace swiftlet::planning {

// Gap frame G (R_G = R_WG, columns in W): x_G along the long side, y_G along the short side,
// z_G the gap normal pointing in the direction of traversal (from the approach side through the
// opening). p_G is the geometric centre of the opening in W.
struct GapPose {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_G = Eigen::Matrix3d::Identity();
  double width_m = 0.80;   // long side (along x_G)
  double height_m = 0.28;  // short side (along y_G)
};

struct TraverseParams {
  double v0_max_mps = 3.0;  // A.4.1
  double d_min_m = 0.25;    // A.4.1 (the thesis prints "0.25 cm"; metres is what the figures show)
  double t_c_min_s = 1e-3;  // keeps d/t_c finite inside the SQP
  double t_c_max_s = 3.0;
  double d_max_m = 5.0;
  double xtol_rel = 1e-10;
  int max_eval = 200;

  template <class V> void visit(V& v) {
    v.num("v0_max_mps", v0_max_mps, 0.1, 20.0, "max speed at the start of the traverse v0,max (A.6), m/s");
    v.num("d_min_m", d_min_m, 0.0, 5.0, "min distance d along e2 from the start to the gap (A.6), m");
    v.num("t_c_min_s", t_c_min_s, 1e-6, 1.0, "lower bound of the time to the gap in the SQP, s");
    v.num("t_c_max_s", t_c_max_s, 0.01, 30.0, "upper bound of the time to the gap in the SQP, s");
    v.num("d_max_m", d_max_m, 0.01, 100.0, "upper bound of d in the SQP, m");
    v.num("xtol_rel", xtol_rel, 1e-16, 1e-2, "SLSQP relative tolerance on (d, t_c)");
    v.num("max_eval", max_eval, 10, 100000, "SLSQP evaluation budget");
  }
};

// The ballistic traverse p(t) = p0 + v0 t + a t²/2 (A.5), t ∈ [0, t_exit_s], with a = g_Π.
// {e1, e2, e3} is right-handed, e2 = z_G, e3 = ±y_G (normal of Π), e1 = e2 × e3 = ∓x_G, the sign
// chosen so that g_Π,1 = ⟨g, e1⟩ ≤ 0. Thrust: the body must produce the specific force
// a − g = −⟨g, e3⟩ e3, i.e. collective thrust thrust_mps2 = |⟨g, e3⟩| along z_B = ±e3 and zero
// body rates, so the vehicle's thin axis is along the gap's short side.
struct TraverseTrajectory {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), v0 = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  double t_c = 0.0, d = 0.0, l = 0.0;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(), e3 = Eigen::Vector3d::UnitZ();
  double t_exit_s = 0.0;   // when the vehicle is d beyond the gap along e2 (= 2 t_c iff g_Π,2 = 0)
  double thrust_mps2 = 0.0;  // |⟨g, e3⟩|
  Eigen::Vector3d z_B = Eigen::Vector3d::UnitZ();  // thrust direction during the traverse
  bool ok = false;

  Eigen::Vector3d position(double t) const { return p0 + v0 * t + 0.5 * a * t * t; }
  Eigen::Vector3d velocity(double t) const { return v0 + a * t; }
};

// Plane Π of the gap and g_Π (A.1) without the optimization; fills e1, e2, e3, a, thrust_mps2, z_B.
void traverse_plane(const GapPose& gap, const Eigen::Vector3d& g_W, TraverseTrajectory& out);

// Initial conditions (A.3) for given (d, t_c): l = −g_Π,1 t_c²/2 (A.4 solved for l), p0, v0, and the
// exit time. `out` must hold the plane from traverse_plane(). Returns false when the ballistic
// motion does not cross the gap forward and reach d beyond it.
bool traverse_initial_conditions(const GapPose& gap, double d, double t_c, TraverseTrajectory& out);

// A.6 solved with SLSQP over (d, t_c) (equivalent to (d, l) through A.4, and well defined when
// g_Π,1 = 0, where A.4 degenerates). ok = false if the SQP fails or the result violates a constraint.
TraverseTrajectory plan_traverse(const GapPose& gap, const TraverseParams& params,
                                 const Eigen::Vector3d& g_W = gravity_W());

}  // namespace swiftlet::planning
