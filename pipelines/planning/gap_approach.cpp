// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/gap_approach.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/msg/gravity.hpp"
#include "pipelines/planning/gap_camera_yaw.hpp"

namespace swiftlet::planning {

namespace {
double grid(double centre, double half, int n, int i) {
  return n <= 1 ? centre : centre - half + 2.0 * half * static_cast<double>(i) / static_cast<double>(n - 1);
}

double duration(const ApproachParams& p, int i) {
  return p.n_durations <= 1 ? p.T_min_s
                            : p.T_min_s + (p.T_max_s - p.T_min_s) * static_cast<double>(i) /
                                              static_cast<double>(p.n_durations - 1);
}
// acos to |error| ≤ 2e-8 rad (Abramowitz & Stegun 4.4.46): libm's acos was 60 % of the 40k-candidate
// sampling loop, and θ only feeds an RMS cost.
double acos_approx(double x) {
  const double ax = std::min(std::abs(x), 1.0);
  const double poly =
      ((((((-0.0012624911 * ax + 0.0066700901) * ax - 0.0170881256) * ax + 0.0308918810) * ax - 0.0501743046) * ax +
        0.0889789874) * ax - 0.2145988016) * ax + 1.5707963050;
  const double r = std::sqrt(1.0 - ax) * poly;
  return x >= 0.0 ? r : M_PI - r;
}
}  // namespace

GapApproachPlanner::GapApproachPlanner(const ApproachParams& params)
    : params_(params), r3_B_(params.camera_axis_B.normalized()), k_(r3_B_.z()) {
  params_.n_samples = std::clamp(params_.n_samples, 2, kMaxApproachSamples);
}

int GapApproachPlanner::n_candidates() const {
  return params_.n_start_x * params_.n_start_y * params_.n_start_z * params_.n_durations;
}

MinJerkPrimitive GapApproachPlanner::candidate(int index, const Eigen::Vector3d& p_hover_W,
                                               const TraverseTrajectory& traverse) const {
  // Order: duration fastest, then z, y, x.
  const int iT = index % params_.n_durations;
  int rest = index / params_.n_durations;
  const int iz = rest % params_.n_start_z;
  rest /= params_.n_start_z;
  const int iy = rest % params_.n_start_y;
  const int ix = rest / params_.n_start_y;
  AxisState3 start;  // at rest (hover) at the sampled position
  const Eigen::Vector3d& h = params_.start_half_extent_m;
  start.p = {grid(p_hover_W.x(), h.x(), params_.n_start_x, ix), grid(p_hover_W.y(), h.y(), params_.n_start_y, iy),
             grid(p_hover_W.z(), h.z(), params_.n_start_z, iz)};
  start.a.setZero();
  AxisState3 end;
  end.p = traverse.p0;
  end.v = traverse.v0;
  end.a = traverse.a;
  return MinJerkPrimitive(start, end, duration(params_, iT));
}

// θ along the candidate with the camera at the vehicle's centre: the lever arm (a few cm) is small
// against the ≥ d_min distances to the gap, and ignoring it keeps A.9 independent of the yaw.
double GapApproachPlanner::cost_of(const MinJerkPrimitive& prim, const Eigen::Vector3d& p_G, double& theta_rms,
                                   double& d0) const {
  const int n = params_.n_samples;
  const double dt = prim.duration_s() / static_cast<double>(n - 1);
  const double sk = std::sqrt(std::max(0.0, 1.0 - k_ * k_));
  // Polynomial coefficients once per candidate: d(t) = p_G − p(t), f(t) = a(t) − g.
  const AxisState3& s0 = prim.start();
  const Eigen::Vector3d c5 = prim.alpha() / 120.0, c4 = prim.beta() / 24.0, c3 = prim.gamma() / 6.0;
  const Eigen::Vector3d f3 = prim.alpha() / 6.0, f2 = prim.beta() / 2.0, f1 = prim.gamma();
  const Eigen::Vector3d f0 = s0.a - gravity_W(), q0 = p_G - s0.p;
  double sum_sq = 0.0;
  for (int j = 0; j < n; ++j) {
    const double t = dt * static_cast<double>(j);
    const Eigen::Vector3d f = ((f3 * t + f2) * t + f1) * t + f0;
    const Eigen::Vector3d d = q0 - ((((c5 * t + c4) * t + c3) * t + 0.5 * s0.a) * t + s0.v) * t;
    // A.9 with z_b = f/‖f‖ folded in: cos θ = (sk ‖d × f‖ + k ⟨d, f⟩) / (‖d‖ ‖f‖).
    const double df = d.dot(f), nn = d.squaredNorm() * f.squaredNorm();
    // Without thrust the attitude is not fixed by the trajectory; count the sample as a right angle.
    double theta = 0.5 * M_PI;
    if (nn > 1e-18) {
      const double c = (sk * std::sqrt(std::max(0.0, nn - df * df)) + k_ * df) / std::sqrt(nn);
      theta = acos_approx(c);
    }
    sum_sq += theta * theta;
  }
  theta_rms = std::sqrt(sum_sq / static_cast<double>(n));
  d0 = q0.norm();
  return theta_rms / params_.theta_bar_rad + d0 / params_.d_bar_m;  // A.10
}

bool GapApproachPlanner::feasible(const MinJerkPrimitive& prim, Feasibility& why) const {
  const Eigen::Vector3d ground(0.0, 0.0, params_.ground_z_m + params_.ground_clearance_m);
  if (!check_position_halfspace(prim, ground, Eigen::Vector3d::UnitZ())) {
    why = Feasibility::Infeasible;
    return false;
  }
  why = check_inputs(prim, params_.limits);
  return why == Feasibility::Feasible;  // Indeterminate counts as infeasible (A.5.1)
}

CandidateEval GapApproachPlanner::evaluate_candidate(int index, const Eigen::Vector3d& p_hover_W, const GapPose& gap,
                                                     const TraverseTrajectory& traverse) const {
  const MinJerkPrimitive prim = candidate(index, p_hover_W, traverse);
  CandidateEval e;
  e.cost = cost_of(prim, gap.p_G, e.theta_rms_rad, e.d0_m);
  Feasibility why;
  e.feasible = feasible(prim, why);
  return e;
}

const ApproachPlan& GapApproachPlanner::plan(const Eigen::Vector3d& p_hover_W, const GapPose& gap,
                                             const TraverseTrajectory& traverse) {
  p_gap_W_ = gap.p_G;
  target_.p = traverse.p0;
  target_.v = traverse.v0;
  target_.a = traverse.a;
  ApproachPlan best;
  best.cost = std::numeric_limits<double>::infinity();
  const int n = n_candidates();
  for (int i = 0; i < n; ++i) {
    const MinJerkPrimitive prim = candidate(i, p_hover_W, traverse);
    double theta_rms, d0;
    const double J = cost_of(prim, gap.p_G, theta_rms, d0);
    // Only a candidate that would become the best needs the (costlier) feasibility test; the
    // selection equals "cheapest among all feasible".
    if (!(J < best.cost)) continue;
    Feasibility why;
    if (!feasible(prim, why)) continue;
    best.prim = prim;
    best.cost = J;
    best.theta_rms_rad = theta_rms;
    best.d0_m = d0;
    best.candidate = i;
    best.ok = true;
  }
  if (best.ok) {
    fill_yaw(best);
    plan_ = best;
  } else {
    plan_.ok = false;
  }
  return plan_;
}

ReplanResult GapApproachPlanner::replan(const AxisState3& current, double t_remaining_s) {
  ReplanResult r;
  if (!plan_.ok || t_remaining_s < params_.replan_min_duration_s) return r;
  const int m = std::max(1, params_.n_replan_durations);
  const int half = std::max(1, m / 2);
  for (int i = 0; i < m; ++i) {
    // 0, −1, +1, −2, +2, ... steps of spread/half: the remaining time first, then its neighbours.
    const int step = (i + 1) / 2;
    const double sign = (i % 2 == 1) ? -1.0 : 1.0;
    const double T = t_remaining_s * (1.0 + sign * params_.replan_spread * static_cast<double>(step) / half);
    if (T < params_.replan_min_duration_s) continue;
    const MinJerkPrimitive prim(current, target_, T);
    if (!feasible(prim, r.last_check)) continue;
    plan_.prim = prim;
    double theta_rms, d0;
    plan_.cost = cost_of(prim, p_gap_W_, theta_rms, d0);
    plan_.theta_rms_rad = theta_rms;
    plan_.d0_m = d0;
    plan_.candidate = -1;
    fill_yaw(plan_);
    r.replanned = true;
    r.duration_s = T;
    return r;
  }
  return r;
}

void GapApproachPlanner::fill_yaw(ApproachPlan& plan) const {
  const int n = params_.n_samples;
  plan.n_samples = n;
  const double dt = plan.prim.duration_s() / static_cast<double>(n - 1);
  double prev = 0.0;
  for (int j = 0; j < n; ++j) {
    plan.t_s[static_cast<size_t>(j)] = dt * static_cast<double>(j);
    const Eigen::Vector3d f = plan.prim.acceleration(plan.t_s[static_cast<size_t>(j)]) - gravity_W();
    const Eigen::Vector3d d = p_gap_W_ - plan.prim.position(plan.t_s[static_cast<size_t>(j)]);
    prev = f.norm() > 1e-9 ? camera_yaw(d, f.normalized(), r3_B_, prev) : prev;
    plan.yaw_rad[static_cast<size_t>(j)] = prev;
  }
}

double GapApproachPlanner::yaw_at(double t_s) const {
  const double t = std::clamp(t_s, 0.0, plan_.prim.duration_s());
  const Eigen::Vector3d f = plan_.prim.acceleration(t) - gravity_W();
  if (f.norm() <= 1e-9) return plan_.n_samples > 0 ? plan_.yaw_rad[static_cast<size_t>(plan_.n_samples - 1)] : 0.0;
  return camera_yaw(p_gap_W_ - plan_.prim.position(t), f.normalized(), r3_B_, 0.0);
}

}  // namespace swiftlet::planning
