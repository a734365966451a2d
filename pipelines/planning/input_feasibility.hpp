// SPDX-License-Identifier: Apache-2.0
// Feasibility tests for MinJerkPrimitive (Mueller, Hehn, D'Andrea 2015; DESIGN §8; thesis A.5.1,
// F.2.4). Inputs: mass-normalized thrust f(t) = ‖a(t) − g‖ ∈ [f_min, f_max] and the body-rate
// bound ‖ω‖ ≤ ‖j(t)‖ / f(t) ≤ ω_max, decided by recursive bisection of [0, T]. Position: a
// halfspace (e.g. the ground) and an axis-aligned box, decided exactly from the roots of v(t).
#pragma once
#include <Eigen/Core>

#include "pipelines/planning/min_jerk_primitive.hpp"

namespace swiftlet::planning {

struct InputLimits {
  double f_min_mps2 = 5.0;
  double f_max_mps2 = 30.0;
  double omega_max_radps = 20.0;
  double min_section_s = 0.02;

  template <class V>
  void visit(V& v) {
    v.num("f_min_mps2", f_min_mps2, 0.0, 100.0, "minimum mass-normalized collective thrust, m/s^2");
    v.num("f_max_mps2", f_max_mps2, 0.0, 200.0, "maximum mass-normalized collective thrust, m/s^2");
    v.num("omega_max_radps", omega_max_radps, 0.0, 100.0, "bound on |jerk| / thrust (body-rate norm), rad/s");
    v.num("min_section_s", min_section_s, 1e-4, 10.0, "shortest section the recursive test splits, s");
  }
};

// Indeterminate: the recursion reached min_section_s undecided; callers count it as infeasible.
enum class Feasibility { Feasible, Infeasible, Indeterminate };

// Decides the constraint set {f_min ≤ f(t) ≤ f_max, ‖j(t)‖ ≤ ω_max f(t)} on [0, T]. The rate
// part is the conservative bound of DESIGN §8 (it upper-bounds the true ‖ω_xy‖), so Infeasible
// may also mean "the bound is violated somewhere" while the true rates would be fine.
// Allocation-free; typically a few tens of ns.
Feasibility check_inputs(const MinJerkPrimitive& prim, const InputLimits& limits);

// True iff normal · (p(t) − point) ≥ 0 for all t in [0, T] (normal need not be unit length).
bool check_position_halfspace(const MinJerkPrimitive& prim, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& normal);

// True iff lo ≤ p(t) ≤ hi componentwise for all t in [0, T].
bool check_position_box(const MinJerkPrimitive& prim, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

}  // namespace swiftlet::planning
