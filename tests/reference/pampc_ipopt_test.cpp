// SPDX-License-Identifier: Apache-2.0
// Ipopt reference for the PAMPC's SQP real-time iterations (App. B.4, issue 04): the same NLP
// (pampc_nlp.hpp) is solved by Ipopt to 1e-10, and repeated RTIs of PampcRti from the same
// initial state must converge to its optimum (state and input trajectories within 1e-3 relative)
// on a hover-to-hover pose jump and on a circle, both with the perception cost on. An SQP with a
// Gauss–Newton Hessian and exact gradients has the NLP's KKT points as its fixed points, so any
// gap beyond the solvers' accuracy means the RTI loop solves a different problem.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pampc_nlp.hpp"
#include "pipelines/control/pampc/pampc_reference.hpp"

namespace swiftlet::control::pampc::reference {
namespace {

constexpr double kG = kGravity_mps2;
constexpr double kIpoptTol = 1e-10;
constexpr double kAgreementTol = 1e-3;  // relative, state and input trajectories (issue 04)
constexpr double kRtiUpdateTol = 1e-10;
constexpr int kRtiMaxIterations = 200;

size_t at(int i) { return static_cast<size_t>(i); }

StateVec hover_at(const Eigen::Vector3d& p) {
  StateVec x = StateVec::Zero();
  x.segment<3>(0) = p;
  x(3) = 1.0;  // q = identity (w first)
  return x;
}

struct Scenario {
  std::string name;
  PampcRtiParams params;  // model params carry the point of interest
  StateVec x0 = StateVec::Zero();
  std::array<StageReference, kN + 1> refs{};
};

// B.5.2's hover-to-hover experiment: hover at (0, 0, 1), target hover at (1, 1, 1), the point of
// interest ahead and below, 27 deg above the optical axis at the start: keeping it centred
// asks for a nose-up attitude that hovering cannot hold, so the perception cost shapes the path.
Scenario hover_to_hover() {
  Scenario s;
  s.name = "hover_to_hover";
  s.params.model.p_f_W = Eigen::Vector3d(3.0, 0.5, 0.0);
  s.x0 = hover_at({0.0, 0.0, 1.0});
  StageReference target;
  target.x_ref = hover_at({1.0, 1.0, 1.0});
  target.u_ref(0) = kG;
  s.refs.fill(target);
  return s;
}

// A circle of radius 2 m at 2.5 m/s, 1.5 m above the point of interest at its centre on the
// ground, heading towards the centre; references from differential flatness (pampc_reference.hpp),
// the initial state on the circle.
Scenario circle(double theta0 = 0.0) {
  constexpr double kRadius = 2.0;
  constexpr double kSpeed = 2.5;
  constexpr double kHeight = 1.5;
  const double w = kSpeed / kRadius;
  Scenario s;
  s.name = "circle";
  s.params.model.p_f_W = Eigen::Vector3d::Zero();
  const double dt = s.params.model.dt_s;
  for (int k = 0; k <= kN; ++k) {
    const double th = theta0 + w * dt * k;
    msg::ReferenceState r;
    r.p_W = Eigen::Vector3d(kRadius * std::cos(th), kRadius * std::sin(th), kHeight);
    r.v_W = kRadius * w * Eigen::Vector3d(-std::sin(th), std::cos(th), 0.0);
    r.a_W = -kRadius * w * w * Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
    r.yaw_rad = th + M_PI;
    s.refs[at(k)] = stage_reference(r, kG);
    // x - x_ref subtracts quaternions componentwise: keep consecutive references on one sign.
    if (k > 0 && s.refs[at(k)].x_ref.segment<4>(3).dot(s.refs[at(k - 1)].x_ref.segment<4>(3)) < 0.0) {
      s.refs[at(k)].x_ref.segment<4>(3) *= -1.0;
    }
  }
  s.x0 = s.refs[0].x_ref;
  return s;
}

// The NLP PampcRti approximates: its weights (stage weights times the perception weight, terminal
// weights at N) and its initial guess after reset(x0) (hover at x0 on every stage).
PampcProblem problem_of(const Scenario& s, const PampcModel& model) {
  PampcProblem p;
  p.x0 = s.x0;
  p.refs = s.refs;
  p.stage_weights = model.stage_weights();
  p.stage_weights.q_p *= s.params.perception_weight;
  p.terminal_q_x = model.terminal_weights().q_x;
  InputVec hover = InputVec::Zero();
  hover(0) = model.params().gravity_mps2;
  p.guess.x.fill(s.x0);
  p.guess.u.fill(hover);
  return p;
}

struct RtiRun {
  Trajectory solution;
  int iterations = 0;
  double last_update = std::numeric_limits<double>::infinity();
  bool all_ok = true;
};

Trajectory trajectory_of(const PampcRti& mpc) {
  Trajectory t;
  for (int k = 0; k <= kN; ++k) t.x[at(k)] = mpc.states()[at(k)];
  for (int k = 0; k < kN; ++k) t.u[at(k)] = mpc.inputs()[at(k)];
  return t;
}

double max_change(const Trajectory& a, const Trajectory& b) {
  double m = 0.0;
  for (int k = 0; k <= kN; ++k) m = std::max(m, (a.x[at(k)] - b.x[at(k)]).cwiseAbs().maxCoeff());
  for (int k = 0; k < kN; ++k) m = std::max(m, (a.u[at(k)] - b.u[at(k)]).cwiseAbs().maxCoeff());
  return m;
}

const RiccatiIpmParams kControllerQp = PampcRtiParams{}.qp;

// Repeated RTIs from x0 until the update is below kRtiUpdateTol (or max_iterations). By default
// the QP is solved tighter than the controller does (1e-6 / 1e-7 is enough for one RTI per tick):
// here the fixed point itself is under test, and the QP's residual bounds how still it can stand.

RtiRun run_rti(const Scenario& s, double perception_scale, int max_iterations, const RiccatiIpmParams* qp = nullptr) {
  PampcRtiParams params = s.params;
  params.perception_weight = perception_scale;
  if (qp != nullptr) {
    params.qp = *qp;
  } else {
    params.qp.tol_stationarity = 1e-12;
    params.qp.tol_feasibility = 1e-12;
    params.qp.tol_complementarity = 1e-12;
    params.qp.max_iterations = 100;
  }
  PampcRti mpc;
  RtiRun run;
  if (!mpc.init(params)) {
    run.all_ok = false;
    return run;
  }
  mpc.reset(s.x0);
  for (int k = 0; k <= kN; ++k) mpc.set_reference(k, s.refs[at(k)]);
  mpc.set_point_of_interest(s.params.model.p_f_W);
  Trajectory prev = trajectory_of(mpc);
  for (run.iterations = 1; run.iterations <= max_iterations; ++run.iterations) {
    // A fixed x0: prepare() solves the QP for it, feedback() has nothing left to correct.
    const bool prepared = mpc.prepare(s.x0);
    run.all_ok = mpc.feedback(s.x0).ok && prepared && run.all_ok;
    const Trajectory now = trajectory_of(mpc);
    run.last_update = max_change(now, prev);
    prev = now;
    if (run.last_update < kRtiUpdateTol) break;
  }
  run.iterations = std::min(run.iterations, max_iterations);
  run.solution = prev;
  return run;
}

struct Agreement {
  double x_rel = 0.0;  // max_k ||x_k - x*_k||_inf / max(1, max_k ||x*_k||_inf)
  double u_rel = 0.0;
  int x_stage = 0;  // stage of the largest gap
  int u_stage = 0;
};

Agreement agreement(const Trajectory& t, const Trajectory& ref) {
  double x_scale = 1.0;
  double u_scale = 1.0;
  for (const StateVec& x : ref.x) x_scale = std::max(x_scale, x.cwiseAbs().maxCoeff());
  for (const InputVec& u : ref.u) u_scale = std::max(u_scale, u.cwiseAbs().maxCoeff());
  Agreement a;
  for (int k = 0; k <= kN; ++k) {
    const double e = (t.x[at(k)] - ref.x[at(k)]).cwiseAbs().maxCoeff() / x_scale;
    if (e > a.x_rel) {
      a.x_rel = e;
      a.x_stage = k;
    }
  }
  for (int k = 0; k < kN; ++k) {
    const double e = (t.u[at(k)] - ref.u[at(k)]).cwiseAbs().maxCoeff() / u_scale;
    if (e > a.u_rel) {
      a.u_rel = e;
      a.u_stage = k;
    }
  }
  return a;
}

// Largest violation of the boxes B.11-B.13 (velocity for k >= 1) and the stage where it is.
struct Violation {
  double amount = 0.0;
  int stage = -1;
};

Violation bound_violation(const Trajectory& t, const PampcModelParams& p) {
  Violation v;
  const auto note = [&v](double amount, int k) {
    if (amount > v.amount) v = {amount, k};
  };
  for (int k = 0; k < kN; ++k) {
    const InputVec& u = t.u[at(k)];
    note(std::max(p.c_min_mps2 - u(0), u(0) - p.c_max_mps2), k);
    for (int i = 0; i < 3; ++i) note(std::abs(u(1 + i)) - p.omega_max_radps(i), k);
  }
  for (int k = 1; k <= kN; ++k) note(t.x[at(k)].tail<3>().cwiseAbs().maxCoeff() - p.v_max_mps, k);
  return v;
}

double dynamics_defect(const Trajectory& t, const PampcModel& model) {
  double d = 0.0;
  for (int k = 0; k < kN; ++k) {
    d = std::max(d, (t.x[at(k + 1)] - model.rk4(t.x[at(k)], t.u[at(k)])).cwiseAbs().maxCoeff());
  }
  return d;
}

// Active input/velocity bounds at the reference optimum, as "c_max@k", "v_y@k", ...: the check
// exercises the boxes only where some are active.
std::vector<std::string> active_bounds(const Trajectory& t, const PampcModelParams& p) {
  constexpr double kActive = 1e-6;
  std::vector<std::string> out;
  const auto note = [&out](bool active, const std::string& what, int k) {
    if (active) out.push_back(what + "@" + std::to_string(k));
  };
  const char* axis[] = {"x", "y", "z"};
  for (int k = 0; k < kN; ++k) {
    const InputVec& u = t.u[at(k)];
    note(u(0) - p.c_min_mps2 < kActive, "c_min", k);
    note(p.c_max_mps2 - u(0) < kActive, "c_max", k);
    for (int i = 0; i < 3; ++i) {
      note(p.omega_max_radps(i) - std::abs(u(1 + i)) < kActive, std::string("omega_") + axis[i], k);
    }
  }
  for (int k = 1; k <= kN; ++k) {
    for (int i = 0; i < 3; ++i) {
      note(p.v_max_mps - std::abs(t.x[at(k)](7 + i)) < kActive, std::string("v_") + axis[i], k);
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : " ") + i;
  return s.empty() ? "none" : s;
}

// Each scenario's Ipopt optimum, solved once per test binary run.
struct Reference {
  PampcModel model{PampcModelParams{}};
  IpoptOutcome ipopt;
};

const Reference& reference_of(const Scenario& s) {
  static std::map<std::string, std::unique_ptr<Reference>> cache;
  std::unique_ptr<Reference>& r = cache[s.name];
  if (!r) {
    r = std::make_unique<Reference>();
    r->model = PampcModel(s.params.model);
    r->ipopt = solve_with_ipopt(r->model, problem_of(s, r->model), Hessian::kFiniteDifference, kIpoptTol);
  }
  return *r;
}

void record(const std::string& key, double value) {
  std::ostringstream os;
  os.precision(3);
  os << value;
  ::testing::Test::RecordProperty(key, os.str());
}

void check_rti_converges_to_ipopt(const Scenario& s) {
  const Reference& ref = reference_of(s);
  ASSERT_EQ(ref.ipopt.status, Ipopt::Solve_Succeeded) << s.name;
  const Trajectory& opt = ref.ipopt.solution;
  const PampcModelParams& p = s.params.model;
  EXPECT_LE(bound_violation(opt, p).amount, 1e-9);
  EXPECT_LE(dynamics_defect(opt, ref.model), 1e-9);
  EXPECT_LE((opt.x[0] - s.x0).cwiseAbs().maxCoeff(), 1e-9);

  const RtiRun rti = run_rti(s, 1.0, kRtiMaxIterations);
  EXPECT_TRUE(rti.all_ok) << "an RTI failed (prepare or feedback)";
  EXPECT_LT(rti.last_update, kRtiUpdateTol) << "RTI did not converge in " << kRtiMaxIterations << " iterations";
  const Agreement a = agreement(rti.solution, opt);
  EXPECT_LE(a.x_rel, kAgreementTol) << "worst state gap at stage " << a.x_stage;
  EXPECT_LE(a.u_rel, kAgreementTol) << "worst input gap at stage " << a.u_stage;
  const Violation viol = bound_violation(rti.solution, p);
  const double defect = dynamics_defect(rti.solution, ref.model);
  EXPECT_LE(viol.amount, 1e-6) << "RTI solution outside the boxes at stage " << viol.stage;
  EXPECT_LE(defect, 1e-6) << "RTI solution does not satisfy the RK4 dynamics";
  EXPECT_EQ(rti.solution.x[0], s.x0);

  // With the controller's own (looser) QP tolerances the fixed point can move by the QP's residual.
  const RtiRun loose = run_rti(s, 1.0, kRtiMaxIterations, &kControllerQp);
  EXPECT_TRUE(loose.all_ok);
  const Agreement al = agreement(loose.solution, opt);
  EXPECT_LE(std::max(al.x_rel, al.u_rel), kAgreementTol);

  // Perception matters in these problems: the perception-blind optimum is far from this one.
  const RtiRun blind = run_rti(s, 0.0, kRtiMaxIterations);
  const Agreement ab = agreement(blind.solution, opt);
  EXPECT_GT(std::max(ab.x_rel, ab.u_rel), 10.0 * kAgreementTol) << "perception cost does not shape this problem";

  ::testing::Test::RecordProperty("ipopt_iterations", ref.ipopt.iterations);
  const std::vector<std::string> active = active_bounds(opt, p);
  ::testing::Test::RecordProperty("ipopt_active_bounds", joined(active));
  record("ipopt_objective", ref.ipopt.objective);
  ::testing::Test::RecordProperty("rti_iterations", rti.iterations);
  record("rti_last_update", rti.last_update);
  record("x_rel_gap", a.x_rel);
  record("u_rel_gap", a.u_rel);
  record("rti_bound_violation", viol.amount);
  record("rti_dynamics_defect", defect);
  record("controller_qp_tol_x_rel_gap", al.x_rel);
  record("controller_qp_tol_u_rel_gap", al.u_rel);
  record("no_perception_x_rel_gap", ab.x_rel);
  record("no_perception_u_rel_gap", ab.u_rel);
  std::cout << s.name << ": ipopt " << ref.ipopt.iterations << " it, f* = " << ref.ipopt.objective
            << ", active bounds: " << joined(active) << " | rti " << rti.iterations << " it, last update "
            << rti.last_update << ", gap x " << a.x_rel << " (stage " << a.x_stage << ") u " << a.u_rel << " (stage "
            << a.u_stage << "), bound violation " << viol.amount << " (stage " << viol.stage << "), defect "
            << defect << " | controller QP tol: " << loose.iterations << " it, gap x " << al.x_rel << " u "
            << al.u_rel << " | no perception: gap x " << ab.x_rel << " u " << ab.u_rel << "\n";
}

TEST(PampcNlp, GradientAndConstraintJacobianMatchCentralDifferences) {
  const Scenario s = circle();
  const PampcModel model(s.params.model);
  PampcProblem problem = problem_of(s, model);
  PampcNlp nlp(model, problem);
  // A generic point: the circle's references (flying, perception on) with random offsets.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-0.1, 0.1);
  std::vector<double> z(PampcNlp::kNumVars);
  Trajectory t;
  for (int k = 0; k <= kN; ++k) t.x[at(k)] = s.refs[at(k)].x_ref;
  for (int k = 0; k < kN; ++k) t.u[at(k)] = s.refs[at(k)].u_ref;
  PampcNlp::pack(t, z.data());
  for (double& v : z) v += d(rng);

  std::vector<double> grad(z.size());
  ASSERT_TRUE(nlp.eval_grad_f(PampcNlp::kNumVars, z.data(), true, grad.data()));
  constexpr double h = 1e-6;
  double grad_scale = 1.0;
  for (double g : grad) grad_scale = std::max(grad_scale, std::abs(g));
  double grad_err = 0.0;
  // Constraint Jacobian in the sparsity pattern Ipopt gets, densified.
  int nnz = 0;
  {
    Ipopt::Index n = 0, m = 0, nh = 0;
    Ipopt::TNLP::IndexStyleEnum style{};
    ASSERT_TRUE(nlp.get_nlp_info(n, m, nnz, nh, style));
  }
  std::vector<Ipopt::Index> rows(at(nnz)), cols(at(nnz));
  std::vector<double> vals(at(nnz));
  ASSERT_TRUE(nlp.eval_jac_g(PampcNlp::kNumVars, nullptr, true, PampcNlp::kNumCons, nnz, rows.data(), cols.data(),
                             nullptr));
  ASSERT_TRUE(
      nlp.eval_jac_g(PampcNlp::kNumVars, z.data(), true, PampcNlp::kNumCons, nnz, nullptr, nullptr, vals.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(PampcNlp::kNumCons, PampcNlp::kNumVars);
  for (size_t e = 0; e < vals.size(); ++e) J(rows[e], cols[e]) += vals[e];
  Eigen::MatrixXd J_fd(PampcNlp::kNumCons, PampcNlp::kNumVars);
  Eigen::VectorXd g_hi(PampcNlp::kNumCons), g_lo(PampcNlp::kNumCons);
  for (size_t i = 0; i < z.size(); ++i) {
    std::vector<double> hi = z, lo = z;
    hi[i] += h;
    lo[i] -= h;
    double f_hi = 0.0, f_lo = 0.0;
    ASSERT_TRUE(nlp.eval_f(PampcNlp::kNumVars, hi.data(), true, f_hi));
    ASSERT_TRUE(nlp.eval_f(PampcNlp::kNumVars, lo.data(), true, f_lo));
    grad_err = std::max(grad_err, std::abs((f_hi - f_lo) / (2.0 * h) - grad[i]));
    ASSERT_TRUE(nlp.eval_g(PampcNlp::kNumVars, hi.data(), true, PampcNlp::kNumCons, g_hi.data()));
    ASSERT_TRUE(nlp.eval_g(PampcNlp::kNumVars, lo.data(), true, PampcNlp::kNumCons, g_lo.data()));
    J_fd.col(static_cast<Eigen::Index>(i)) = (g_hi - g_lo) / (2.0 * h);
  }
  record("gradient_fd_rel_error", grad_err / grad_scale);
  record("jacobian_fd_abs_error", (J - J_fd).cwiseAbs().maxCoeff());
  EXPECT_LE(grad_err, 1e-6 * grad_scale);
  EXPECT_LE((J - J_fd).cwiseAbs().maxCoeff(), 1e-7);
  // The perception cost is part of this point's gradient (otherwise the check proves less).
  StageQp qp;
  model.linearize_stage(t.x[0], t.u[0], t.x[1], s.refs[0], problem.stage_weights, qp);
  EXPECT_TRUE(qp.perception_active);
}

// The reference itself: Ipopt with an L-BFGS Hessian reaches the same point as with the
// finite-difference Hessian, so the optimum does not hinge on the second-derivative model.
// (L-BFGS stalls at "acceptable" below 1e-7, so it gets that tolerance.)
TEST(PampcNlp, IpoptOptimumDoesNotDependOnTheHessianModel) {
  for (const Scenario& s : {hover_to_hover(), circle()}) {
    const Reference& ref = reference_of(s);
    ASSERT_EQ(ref.ipopt.status, Ipopt::Solve_Succeeded);
    const IpoptOutcome lbfgs = solve_with_ipopt(ref.model, problem_of(s, ref.model), Hessian::kLimitedMemory, 1e-7);
    ASSERT_EQ(lbfgs.status, Ipopt::Solve_Succeeded) << s.name;
    const Agreement a = agreement(lbfgs.solution, ref.ipopt.solution);
    std::cout << s.name << ": L-BFGS " << lbfgs.iterations << " it, gap to FD-Hessian optimum x " << a.x_rel << " u "
              << a.u_rel << "\n";
    record(s.name + "_lbfgs_x_rel_gap", a.x_rel);
    record(s.name + "_lbfgs_u_rel_gap", a.u_rel);
    EXPECT_LE(std::max(a.x_rel, a.u_rel), 1e-6) << s.name;
  }
}

TEST(PampcIpoptReference, HoverToHoverRtiConvergesToTheIpoptOptimum) { check_rti_converges_to_ipopt(hover_to_hover()); }

TEST(PampcIpoptReference, CircleRtiConvergesToTheIpoptOptimum) { check_rti_converges_to_ipopt(circle()); }

// B.13 holds on every stage k >= 1, the terminal one included. Started so that the velocity on
// the circle turns along -y at the end of the horizon, a box just below the speed is active there.
TEST(PampcIpoptReference, VelocityBoxedCircleRtiConvergesToTheIpoptOptimum) {
  Scenario s = circle(M_PI - 2.5 / 2.0 * 0.1 * kN);
  s.name = "circle_velocity_box";
  s.params.model.v_max_mps = 2.45;
  check_rti_converges_to_ipopt(s);
}

// The agreement check has teeth: a slightly perturbed optimum and an RTI stopped early fail it.
TEST(PampcIpoptReference, CheckRejectsTrajectoriesOffTheOptimum) {
  const Scenario s = hover_to_hover();
  const Reference& ref = reference_of(s);
  ASSERT_EQ(ref.ipopt.status, Ipopt::Solve_Succeeded);
  Trajectory perturbed = ref.ipopt.solution;
  perturbed.u[5](0) += 2.0 * kAgreementTol * std::max(1.0, perturbed.u[5].cwiseAbs().maxCoeff());
  EXPECT_GT(agreement(perturbed, ref.ipopt.solution).u_rel, kAgreementTol);
  perturbed = ref.ipopt.solution;
  perturbed.x[12](4) += 2.0 * kAgreementTol * std::max(1.0, perturbed.x[12].cwiseAbs().maxCoeff());
  EXPECT_GT(agreement(perturbed, ref.ipopt.solution).x_rel, kAgreementTol);
  const RtiRun early = run_rti(s, 1.0, 3);
  const Agreement a = agreement(early.solution, ref.ipopt.solution);
  record("three_rti_x_rel_gap", a.x_rel);
  record("three_rti_u_rel_gap", a.u_rel);
  EXPECT_GT(std::max(a.x_rel, a.u_rel), kAgreementTol);
}

}  // namespace
}  // namespace swiftlet::control::pampc::reference
