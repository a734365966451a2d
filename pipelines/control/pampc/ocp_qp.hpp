// SPDX-License-Identifier: Apache-2.0
// The linear-quadratic optimal control problem that one SQP/RTI iteration of the perception-aware
// MPC (App. B.4, cost (B.10), boxes (B.11)-(B.13), multiple-shooting dynamics) hands to its QP
// solver, and that solver's primal-dual solution. Sizes are compile-time (NX states, NU inputs,
// horizon N) so every stage is a fixed-size Eigen block and nothing allocates.
//
//   min  sum_k 1/2 [x_k;u_k]^T [Q_k S_k^T; S_k R_k] [x_k;u_k] + q_k^T x_k + r_k^T u_k
//        + 1/2 x_N^T Q_N x_N + q_N^T x_N
//   s.t. x_0 = x0,  x_{k+1} = A_k x_k + B_k u_k + b_k,  u_lo_k <= u_k <= u_hi_k,
//        x_lo_k <= x_k <= x_hi_k (k >= 1; +-inf = unbounded)
#pragma once
#include <array>
#include <limits>

#include <Eigen/Core>

namespace swiftlet::control::pampc {

template <int NX, int NU, int N>
struct OcpQp {
  static_assert(NX > 0 && NU > 0 && N > 0, "OcpQp needs positive sizes");
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  VecX x0;
  std::array<MatXX, N> A;
  std::array<MatXU, N> B;
  std::array<VecX, N> b;
  std::array<MatXX, N + 1> Q;  // Q[0] is unused: x_0 is fixed
  std::array<MatUX, N> S;      // cross term u^T S x
  std::array<MatUU, N> R;
  std::array<VecX, N + 1> q;   // q[0] unused
  std::array<VecU, N> r;
  std::array<VecU, N> u_lo, u_hi;
  std::array<VecX, N + 1> x_lo, x_hi;  // [0] unused

  OcpQp() { set_zero(); }

  // All data zero, all bounds open.
  void set_zero() {
    x0.setZero();
    for (int k = 0; k < N; ++k) {
      A[k].setZero();
      B[k].setZero();
      b[k].setZero();
      S[k].setZero();
      R[k].setZero();
      r[k].setZero();
    }
    for (int k = 0; k <= N; ++k) {
      Q[k].setZero();
      q[k].setZero();
    }
    clear_bounds();
  }

  void clear_bounds() {
    for (int k = 0; k < N; ++k) {
      u_lo[k].setConstant(-kInf);
      u_hi[k].setConstant(kInf);
    }
    for (int k = 0; k <= N; ++k) {
      x_lo[k].setConstant(-kInf);
      x_hi[k].setConstant(kInf);
    }
  }
};

// KKT convention (what the multipliers mean): with lambda[k] the multiplier of
// x_{k+1} = A_k x_k + B_k u_k + b_k, the returned point satisfies
//   R_k u_k + S_k x_k + r_k + B_k^T lambda[k] - z_u_lo[k] + z_u_hi[k] = 0
//   Q_k x_k + S_k^T u_k + q_k + A_k^T lambda[k] - lambda[k-1] - z_x_lo[k] + z_x_hi[k] = 0 (0<k<N)
//   Q_N x_N + q_N - lambda[N-1] - z_x_lo[N] + z_x_hi[N] = 0
// with z >= 0, zero on open bounds, and z_lo o (y - lo) = z_hi o (hi - y) = 0.
template <int NX, int NU, int N>
struct OcpQpSolution {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  std::array<VecX, N + 1> x;
  std::array<VecU, N> u;
  std::array<VecX, N> lambda;
  std::array<VecU, N> z_u_lo, z_u_hi;
  std::array<VecX, N + 1> z_x_lo, z_x_hi;  // [0] always zero

  OcpQpSolution() { set_zero(); }

  void set_zero() {
    for (int k = 0; k < N; ++k) {
      u[k].setZero();
      lambda[k].setZero();
      z_u_lo[k].setZero();
      z_u_hi[k].setZero();
    }
    for (int k = 0; k <= N; ++k) {
      x[k].setZero();
      z_x_lo[k].setZero();
      z_x_hi[k].setZero();
    }
  }

  // Moves everything one stage earlier and repeats the last stage: the usual RTI warm start
  // when the horizon advances by one discretization step.
  void shift() {
    for (int k = 0; k + 1 < N; ++k) {
      u[k] = u[k + 1];
      lambda[k] = lambda[k + 1];
      z_u_lo[k] = z_u_lo[k + 1];
      z_u_hi[k] = z_u_hi[k + 1];
    }
    for (int k = 0; k < N; ++k) {
      x[k] = x[k + 1];
      z_x_lo[k] = z_x_lo[k + 1];
      z_x_hi[k] = z_x_hi[k + 1];
    }
  }
};

}  // namespace swiftlet::control::pampc
