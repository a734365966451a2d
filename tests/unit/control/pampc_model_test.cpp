// SPDX-License-Identifier: Apache-2.0
// PAMPC model (B.3–B.10): RK4 and perception Jacobians against central differences, hover
// equilibrium, projection geometry and image-velocity sign, s_dot against d s/dt along a simulated
// trajectory, Gauss–Newton stage data against finite differences of the cost, depth constraint.
#include "pipelines/control/pampc/pampc_model.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"

namespace swiftlet::control::pampc {
namespace {

constexpr double kG = kGravity_mps2;

StateVec make_state(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const Eigen::Vector3d& v) {
  StateVec x;
  x << p, q.w(), q.x(), q.y(), q.z(), v;
  return x;
}

Eigen::Quaterniond quat_of(const StateVec& x) { return Eigen::Quaterniond(x(3), x(4), x(5), x(6)); }

Eigen::Matrix3d R_BC_of(const PampcModelParams& p) {
  return Eigen::Quaterniond(p.q_BC(0), p.q_BC(1), p.q_BC(2), p.q_BC(3)).normalized().toRotationMatrix();
}

// A random flying state with unit quaternion, and a random input.
struct RandomPoint {
  StateVec x;
  InputVec u;
};
RandomPoint random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(d(rng), d(rng), d(rng)).normalized();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5 * d(rng), axis));
  RandomPoint r;
  r.x = make_state(Eigen::Vector3d(d(rng), d(rng), 1.0 + d(rng)), q, Eigen::Vector3d(d(rng), d(rng), d(rng)));
  r.u << kG + 3.0 * d(rng), 2.0 * d(rng), 2.0 * d(rng), d(rng);
  return r;
}

template <class M> void expect_close_rel(const M& a, const M& b, double tol, const char* what) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol * scale) << what << "\n" << a << "\nvs\n" << b;
}

TEST(PampcModel, Rk4JacobiansMatchCentralDifferences) {
  const PampcModel model{PampcModelParams{}};
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const RandomPoint pt = random_point(rng);
    StateVec xn;
    MatrixXX A;
    MatrixXU B;
    model.rk4(pt.x, pt.u, xn, A, B);
    expect_close_rel(xn, model.rk4(pt.x, pt.u), 1e-14, "value");
    const double h = 1e-6;
    MatrixXX A_fd;
    MatrixXU B_fd;
    for (int j = 0; j < kNx; ++j) {
      StateVec e = StateVec::Zero();
      e(j) = h;
      A_fd.col(j) = (model.rk4(pt.x + e, pt.u) - model.rk4(pt.x - e, pt.u)) / (2.0 * h);
    }
    for (int j = 0; j < kNu; ++j) {
      InputVec e = InputVec::Zero();
      e(j) = h;
      B_fd.col(j) = (model.rk4(pt.x, pt.u + e) - model.rk4(pt.x, pt.u - e)) / (2.0 * h);
    }
    expect_close_rel(A, A_fd, 1e-6, "A");
    expect_close_rel(B, B_fd, 1e-6, "B");
  }
}

TEST(PampcModel, HoverIsAnEquilibrium) {
  const PampcModel model{PampcModelParams{}};
  const StateVec x = make_state(Eigen::Vector3d(1.0, -2.0, 3.0),
                                Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())),
                                Eigen::Vector3d::Zero());
  const InputVec u(kG, 0.0, 0.0, 0.0);
  EXPECT_LE(model.dynamics(x, u).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((model.rk4(x, u) - x).cwiseAbs().maxCoeff(), 1e-12);
  // More thrust climbs; a positive pitch rate (nose down) tilts thrust forward, +x in W.
  EXPECT_GT(model.rk4(x, InputVec(kG + 1.0, 0, 0, 0))(2), x(2));
  const StateVec level = make_state(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  EXPECT_GT(model.rk4(level, InputVec(kG, 0.0, 1.0, 0.0))(7), 0.0);
}

TEST(PampcModel, ConstantRatesRotateLikeTheExactExponential) {
  const PampcModel model{PampcModelParams{}};
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, -0.5, 0.3).normalized()));
  const StateVec x = make_state(Eigen::Vector3d::Zero(), q0, Eigen::Vector3d::Zero());
  const Eigen::Vector3d omega_B(0.8, -1.2, 0.5);
  const InputVec u(kG, omega_B.x(), omega_B.y(), omega_B.z());
  // q(dt) = q0 (x) exp(omega_B dt / 2): rates are in the body frame, right multiplication.
  const double dt = model.params().dt_s;
  const Eigen::Quaterniond q_exact =
      q0 * Eigen::Quaterniond(Eigen::AngleAxisd(omega_B.norm() * dt, omega_B.normalized()));
  const StateVec xn = model.rk4(x, u);
  const Eigen::Vector4d q_exact_wxyz(q_exact.w(), q_exact.x(), q_exact.y(), q_exact.z());
  EXPECT_LE((xn.segment<4>(3) - q_exact_wxyz).cwiseAbs().maxCoeff(), 1e-6);
  // The model does not renormalize; RK4 keeps the norm to its truncation error.
  EXPECT_NEAR(xn.segment<4>(3).norm(), 1.0, 1e-6);
}

TEST(PampcModel, DefaultCameraLooksForwardTiltedDown) {
  const PampcModelParams p;
  const Eigen::Matrix3d R_BC = R_BC_of(p);
  const double s = std::sqrt(0.5);
  expect_close_rel(Eigen::Vector3d(R_BC.col(2)), Eigen::Vector3d(s, 0.0, -s), 1e-12, "optical axis");
  expect_close_rel(Eigen::Vector3d(R_BC.col(0)), Eigen::Vector3d(0.0, -1.0, 0.0), 1e-12, "x right");
  EXPECT_GT(-R_BC.col(1).z(), 0.0);  // image y points down
  EXPECT_NEAR(R_BC.determinant(), 1.0, 1e-12);
}

// Places the point of interest `depth` ahead along the optical axis of the camera at state x.
PampcModelParams params_with_poi_on_axis(const StateVec& x, double depth) {
  PampcModelParams p;
  const Eigen::Matrix3d R_WB = quat_of(x).toRotationMatrix();
  p.p_f_W = x.head<3>() + R_WB * (p.p_BC_m + R_BC_of(p) * Eigen::Vector3d(0.0, 0.0, depth));
  return p;
}

TEST(PampcModel, PointOnOpticalAxisProjectsToImageCentre) {
  const StateVec x = make_state(Eigen::Vector3d(0.5, 0.2, 1.5),
                                Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1.0).normalized())),
                                Eigen::Vector3d::Zero());
  const PampcModel model{params_with_poi_on_axis(x, 2.5)};
  const Perception per = model.perception(x, InputVec(kG, 0, 0, 0));
  ASSERT_TRUE(per.in_front);
  EXPECT_NEAR(per.p_f_C.z(), 2.5, 1e-12);
  EXPECT_LE(per.z.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PampcModel, SidewaysMotionMovesPointTheOtherWayInImage) {
  const StateVec x0 = make_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const PampcModel model{params_with_poi_on_axis(x0, 2.0)};
  StateVec x = x0;
  x.tail<3>() << 0.0, 1.0, 0.0;  // flying left (+y_B): the point drifts right in the image, +u
  const PerceptionVec z = model.perception_value(x, InputVec(kG, 0, 0, 0));
  EXPECT_GT(z(2), 0.1);
  EXPECT_NEAR(z(3), 0.0, 1e-12);
  // Yawing left (+omega_z) also moves the point right in the image.
  EXPECT_GT(model.perception_value(x0, InputVec(kG, 0, 0, 1.0))(2), 0.1);
}

TEST(PampcModel, ImageVelocityEqualsDerivativeAlongTrajectory) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    RandomPoint pt = random_point(rng);
    PampcModelParams p = params_with_poi_on_axis(pt.x, 3.0);
    p.p_f_W += Eigen::Vector3d(0.3, -0.2, 0.4);  // off-centre so s != 0
    const double h = 1e-4;
    PampcModelParams p_fine = p;
    p_fine.dt_s = h;
    const PampcModel model{p};
    const StateVec x_plus = PampcModel{p_fine}.rk4(pt.x, pt.u);
    // dt_s is range-checked only by the loader, so a negative step integrates backwards.
    PampcModelParams p_back = p_fine;
    p_back.dt_s = -h;
    const StateVec x_minus = PampcModel{p_back}.rk4(pt.x, pt.u);
    ASSERT_GT(model.point_in_camera(pt.x).z(), 0.5);
    const PerceptionVec z = model.perception_value(pt.x, pt.u);
    const PerceptionVec zp = model.perception_value(x_plus, pt.u);
    const PerceptionVec zm = model.perception_value(x_minus, pt.u);
    const Eigen::Vector2d s_dot_fd = (zp.head<2>() - zm.head<2>()) / (2.0 * h);
    EXPECT_GT(z.head<2>().norm(), 0.05);
    EXPECT_LE((z.tail<2>() - s_dot_fd).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, s_dot_fd.norm()))
        << z.tail<2>().transpose() << " vs " << s_dot_fd.transpose();
  }
}

TEST(PampcModel, PerceptionJacobiansMatchCentralDifferences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const RandomPoint pt = random_point(rng);
    PampcModelParams p = params_with_poi_on_axis(pt.x, 2.0);
    p.p_f_W += Eigen::Vector3d(0.2, 0.3, -0.1);
    const PampcModel model{p};
    const Perception per = model.perception(pt.x, pt.u);
    ASSERT_TRUE(per.in_front);
    expect_close_rel(per.z, model.perception_value(pt.x, pt.u), 1e-14, "z");
    const double h = 1e-6;
    MatrixZX dz_dx;
    MatrixZU dz_du;
    RowX dd_dx;
    for (int j = 0; j < kNx; ++j) {
      StateVec e = StateVec::Zero();
      e(j) = h;
      dz_dx.col(j) = (model.perception_value(pt.x + e, pt.u) - model.perception_value(pt.x - e, pt.u)) / (2 * h);
      dd_dx(j) = (model.point_in_camera(pt.x + e).z() - model.point_in_camera(pt.x - e).z()) / (2 * h);
    }
    for (int j = 0; j < kNu; ++j) {
      InputVec e = InputVec::Zero();
      e(j) = h;
      dz_du.col(j) = (model.perception_value(pt.x, pt.u + e) - model.perception_value(pt.x, pt.u - e)) / (2 * h);
    }
    expect_close_rel(per.dz_dx, dz_dx, 1e-6, "dz_dx");
    expect_close_rel(per.dz_du, dz_du, 1e-6, "dz_du");
    expect_close_rel(per.ddepth_dx, dd_dx, 1e-6, "ddepth_dx");
    EXPECT_LE(per.dz_du.topRows<2>().cwiseAbs().maxCoeff(), 0.0);
  }
}

// Stacked [Q S'; S R] and [q; r].
Eigen::Matrix<double, 14, 14> hessian(const StageQp& qp) {
  Eigen::Matrix<double, 14, 14> H;
  H << qp.Q, qp.S.transpose(), qp.S, qp.R;
  return H;
}
Eigen::Matrix<double, 14, 1> gradient(const StageQp& qp) {
  Eigen::Matrix<double, 14, 1> g;
  g << qp.q, qp.r;
  return g;
}

TEST(PampcModel, GaussNewtonStageMatchesFiniteDifferencesOfCost) {
  std::mt19937 rng(5);
  const RandomPoint pt = random_point(rng);
  PampcModelParams p = params_with_poi_on_axis(pt.x, 2.0);
  p.p_f_W += Eigen::Vector3d(0.3, 0.1, 0.2);
  const PampcModel model{p};
  StageWeights w = model.stage_weights();
  StageReference ref;
  ref.x_ref = pt.x + 0.1 * StateVec::Ones();
  ref.u_ref = InputVec(kG, 0, 0, 0);
  const StateVec x_k1 = pt.x + 0.05 * StateVec::Ones();
  StageQp qp;
  model.linearize_stage(pt.x, pt.u, x_k1, ref, w, qp);
  ASSERT_TRUE(qp.perception_active);
  EXPECT_NEAR(qp.cost, model.stage_cost(pt.x, pt.u, ref, w), 1e-10);
  expect_close_rel(qp.b, StateVec(model.rk4(pt.x, pt.u) - x_k1), 1e-14, "defect");

  // Gradient J'Wr is the exact gradient of 1/2 r'Wr.
  const double h = 1e-6;
  Eigen::Matrix<double, 14, 1> g_fd;
  Eigen::Matrix<double, 18, 14> J_fd;
  auto residual = [&](const StateVec& x, const InputVec& u) {
    Eigen::Matrix<double, 18, 1> r;
    r << x - ref.x_ref, model.perception_value(x, u), u - ref.u_ref;
    return r;
  };
  for (int j = 0; j < 14; ++j) {
    StateVec ex = StateVec::Zero();
    InputVec eu = InputVec::Zero();
    (j < kNx ? ex(j) : eu(j - kNx)) = h;
    g_fd(j) = (model.stage_cost(pt.x + ex, pt.u + eu, ref, w) - model.stage_cost(pt.x - ex, pt.u - eu, ref, w)) / (2 * h);
    J_fd.col(j) = (residual(pt.x + ex, pt.u + eu) - residual(pt.x - ex, pt.u - eu)) / (2 * h);
  }
  expect_close_rel(gradient(qp), g_fd, 1e-6, "gradient");
  Eigen::Matrix<double, 18, 1> W;
  W << w.q_x, w.q_p, w.r_u;
  const Eigen::Matrix<double, 14, 14> H_gn = J_fd.transpose() * W.asDiagonal() * J_fd;
  expect_close_rel(hessian(qp), H_gn, 1e-6, "Gauss-Newton Hessian");
  EXPECT_LE((hessian(qp) - hessian(qp).transpose()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PampcModel, GaussNewtonHessianIsExactAtZeroResidual) {
  // On the reference, hovering, with the point centred: r = 0, so J'WJ is the true Hessian.
  const StateVec x = make_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const InputVec u(kG, 0, 0, 0);
  const PampcModel model{params_with_poi_on_axis(x, 2.0)};
  const StageWeights w = model.stage_weights();
  StageReference ref{x, u};
  StageQp qp;
  model.linearize_stage(x, u, x, ref, w, qp);
  EXPECT_NEAR(qp.cost, 0.0, 1e-20);
  const double h = 1e-5;
  Eigen::Matrix<double, 14, 14> H_fd;
  for (int j = 0; j < 14; ++j) {
    StateVec ex = StateVec::Zero();
    InputVec eu = InputVec::Zero();
    (j < kNx ? ex(j) : eu(j - kNx)) = h;
    StageQp qp_p;
    StageQp qp_m;
    model.linearize_stage(x + ex, u + eu, x, ref, w, qp_p);
    model.linearize_stage(x - ex, u - eu, x, ref, w, qp_m);
    H_fd.col(j) = (gradient(qp_p) - gradient(qp_m)) / (2 * h);
  }
  expect_close_rel(hessian(qp), H_fd, 1e-6, "Hessian");
  // The perception term couples attitude and rates with the image: off-diagonal blocks nonzero.
  EXPECT_GT(qp.S.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(PampcModel, DepthConstraintAndPerceptionSwitchBehindCamera) {
  const StateVec x = make_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const InputVec u(kG, 0, 0, 0);
  {
    const PampcModelParams p = params_with_poi_on_axis(x, 2.0);
    const PampcModel model{p};
    const DepthConstraint dc = model.depth_constraint(x);
    EXPECT_NEAR(dc.depth_m, 2.0, 1e-12);
    EXPECT_NEAR(dc.lower, p.depth_min_m - 2.0, 1e-12);
    EXPECT_LT(dc.lower, 0.0);  // satisfied at dx = 0
    // Moving the body toward the point along the optical axis reduces depth one for one.
    StateVec dx = StateVec::Zero();
    dx.head<3>() = R_BC_of(p).col(2);
    EXPECT_NEAR(dc.row * dx, -1.0, 1e-12);
    EXPECT_NEAR(model.depth_constraint(x + 1.9 * dx).lower, p.depth_min_m - 0.1, 1e-12);
    EXPECT_GT(model.depth_constraint(x + 1.9 * dx).lower, 0.0);  // violated
  }
  {
    const PampcModel model{params_with_poi_on_axis(x, -2.0)};  // behind the camera
    const DepthConstraint dc = model.depth_constraint(x);
    EXPECT_GT(dc.lower, 0.0);
    const Perception per = model.perception(x, u);
    EXPECT_FALSE(per.in_front);
    EXPECT_EQ(per.z, PerceptionVec::Zero());
    StageQp qp;
    const StageWeights w = model.stage_weights();
    model.linearize_stage(x, u, x, StageReference{x, u}, w, qp);
    EXPECT_FALSE(qp.perception_active);
    EXPECT_EQ(qp.S, MatrixUX::Zero());
    EXPECT_EQ(qp.Q, MatrixXX(w.q_x.asDiagonal()));
    EXPECT_EQ(qp.R, MatrixUU(w.r_u.asDiagonal()));
  }
}

TEST(PampcModel, TerminalAndBoxBounds) {
  const PampcModelParams p;
  const PampcModel model{p};
  StateVec x = StateVec::Zero();
  x(3) = 1.0;
  StateVec x_ref = x;
  x_ref(0) = 1.0;
  MatrixXX Q;
  StateVec q;
  const double cost = model.linearize_terminal(x, x_ref, p.q_x_terminal, Q, q);
  EXPECT_NEAR(cost, 0.5 * p.q_x_terminal(0), 1e-12);
  EXPECT_NEAR(q(0), -p.q_x_terminal(0), 1e-12);
  InputVec lo;
  InputVec hi;
  model.input_bounds(InputVec(kG, 1.0, 0.0, 0.0), lo, hi);
  EXPECT_NEAR(lo(0), p.c_min_mps2 - kG, 1e-12);
  EXPECT_NEAR(hi(0), p.c_max_mps2 - kG, 1e-12);
  EXPECT_NEAR(lo(1), -p.omega_max_radps(0) - 1.0, 1e-12);
  EXPECT_NEAR(hi(1), p.omega_max_radps(0) - 1.0, 1e-12);
  x(7) = 2.0;
  Eigen::Vector3d vlo;
  Eigen::Vector3d vhi;
  model.velocity_bounds(x, vlo, vhi);
  EXPECT_NEAR(vhi(0), p.v_max_mps - 2.0, 1e-12);
  EXPECT_NEAR(vlo(1), -p.v_max_mps, 1e-12);
}

}  // namespace
}  // namespace swiftlet::control::pampc
