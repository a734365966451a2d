// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/care_solver.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

namespace swiftlet::control {
namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix21d = Eigen::Matrix<double, 21, 21>;
using Vector21d = Eigen::Matrix<double, 21, 1>;

// Index of the unknown P(i, j) = P(j, i) in the packed upper triangle.
constexpr int sym_index(int i, int j) {
  if (i > j) {
    const int t = i;
    i = j;
    j = t;
  }
  return i * 6 - i * (i - 1) / 2 + (j - i);
}

// Solves Ac^T X + X Ac = -M for symmetric X: one equation per upper-triangle entry (i, j),
//   sum_k Ac(k, i) X(k, j) + X(i, k) Ac(k, j) = -M(i, j).
bool solve_lyapunov(const Matrix6d& Ac, const Matrix6d& M, Matrix6d& X) {
  Matrix21d L = Matrix21d::Zero();
  Vector21d rhs;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      const int r = sym_index(i, j);
      for (int k = 0; k < 6; ++k) {
        L(r, sym_index(k, j)) += Ac(k, i);
        L(r, sym_index(i, k)) += Ac(k, j);
      }
      rhs(r) = -M(i, j);
    }
  }
  const Eigen::PartialPivLU<Matrix21d> lu(L);
  // A (near) singular Lyapunov operator means Ac has eigenvalues summing to ~0: not stabilizing.
  const double det = lu.determinant();
  if (!std::isfinite(det) || det == 0.0) return false;
  const Vector21d x = lu.solve(rhs);
  if (!x.allFinite()) return false;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      X(i, j) = x(sym_index(i, j));
      X(j, i) = X(i, j);
    }
  }
  return true;
}

bool inputs_valid(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                  const Eigen::Matrix3d& R, Eigen::Matrix3d& R_inv) {
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) return false;
  const Eigen::LLT<Eigen::Matrix3d> llt(R);
  if (llt.info() != Eigen::Success) return false;
  R_inv = llt.solve(Eigen::Matrix3d::Identity());
  return R_inv.allFinite() && Q.norm() > 0.0;
}

// Newton–Kleinman: P_{k+1} solves (A - G P_k)^T P + P (A - G P_k) = -(Q + P_k G P_k), G = B R^-1 B^T
// (Q + K^T R K with K = R^-1 B^T P_k). Stops on the relative change of P: when it is below the
// tolerance, or when the quadratic-convergence extrapolation of the next change, C d_k^2 with
// C = d_k / d_{k-1}^2, is (that saves the final confirming Lyapunov solve; the caller still checks
// the residual).
CareStatus newton_kleinman(const Matrix6d& A, const Matrix6d& G, const Matrix6d& Q, Matrix6d& P,
                           const CareOptions& opt, int& iterations) {
  iterations = 0;
  Matrix6d P_next;
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0; it < opt.max_newton_iterations; ++it) {
    const Matrix6d GP = G * P;
    const Matrix6d Ac = A - GP;
    const Matrix6d M = Q + P * GP;
    ++iterations;
    if (!solve_lyapunov(Ac, M, P_next)) return CareStatus::kSingular;
    const double scale = P_next.norm();
    const double change = (P_next - P).norm() / scale;
    P = P_next;
    if (!std::isfinite(change)) return CareStatus::kNotStabilizing;
    if (change <= opt.newton_tolerance) return CareStatus::kOk;
    if (change < 1e-3 && change < 0.1 * previous &&
        change * change * change / (previous * previous) <= opt.newton_tolerance) {
      return CareStatus::kOk;
    }
    previous = change;
  }
  return CareStatus::kNotConverged;
}

CareStatus accept(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                  const Eigen::Matrix3d& R, const Matrix6d& P, const CareOptions& opt,
                  CareResult& result) {
  result.relative_residual = care_relative_residual(A, B, Q, R, P);
  if (!std::isfinite(result.relative_residual)) return CareStatus::kNotStabilizing;
  // With P > 0 and Q > 0 the CARE itself is a Lyapunov certificate that A - B R^-1 B^T P is
  // Hurwitz, so positive definiteness + small residual = the stabilizing solution.
  if (Eigen::LLT<Matrix6d>(P).info() != Eigen::Success) return CareStatus::kNotStabilizing;
  if (result.relative_residual > opt.max_relative_residual) return CareStatus::kNotStabilizing;
  return CareStatus::kOk;
}

}  // namespace

const char* to_string(CareStatus s) {
  switch (s) {
    case CareStatus::kOk: return "ok";
    case CareStatus::kInvalidInput: return "invalid input";
    case CareStatus::kSingular: return "singular";
    case CareStatus::kNotConverged: return "not converged";
    case CareStatus::kNotStabilizing: return "not stabilizing";
  }
  return "?";
}

double care_relative_residual(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                              const Eigen::Matrix3d& R, const Matrix6d& P) {
  const Matrix63d PB = P * B;
  const Matrix6d res =
      A.transpose() * P + P * A - PB * R.llt().solve(PB.transpose()) + Q;
  return res.norm() / Q.norm();
}

CareResult solve_care_cold(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                           const Eigen::Matrix3d& R, Matrix6d& P, const CareOptions& opt) {
  CareResult result;
  Eigen::Matrix3d R_inv;
  if (!inputs_valid(A, B, Q, R, R_inv)) {
    result.status = CareStatus::kInvalidInput;
    return result;
  }
  const Matrix6d G = B * R_inv * B.transpose();

  // Hamiltonian H = [A, -G; -Q, -A^T]; its stable invariant subspace is span [I; P].
  Matrix12d Z;
  Z << A, -G, -Q, -A.transpose();
  bool converged = false;
  double previous_change = std::numeric_limits<double>::infinity();
  for (int it = 0; it < opt.max_sign_iterations && !converged; ++it) {
    const Eigen::PartialPivLU<Matrix12d> lu(Z);
    // Determinant scaling c = |det Z|^(1/12) (from the LU diagonal, in logs to avoid overflow)
    // equalizes the eigenvalue magnitudes and removes the slow initial phase of the iteration.
    double log_det = 0.0;
    for (int k = 0; k < 12; ++k) log_det += std::log(std::abs(lu.matrixLU()(k, k)));
    if (!std::isfinite(log_det)) {
      result.sign_iterations = it + 1;
      result.status = CareStatus::kSingular;
      return result;
    }
    const double c = std::exp(log_det / 12.0);
    const Matrix12d Z_next = 0.5 * (Z / c + c * lu.inverse());
    result.sign_iterations = it + 1;
    if (!Z_next.allFinite()) {
      result.status = CareStatus::kSingular;
      return result;
    }
    const double change = (Z_next - Z).cwiseAbs().colwise().sum().maxCoeff();
    const double scale = Z_next.cwiseAbs().colwise().sum().maxCoeff();
    // Converged, or stalled at the rounding floor in the quadratic phase (Newton polishes that).
    converged = change <= opt.sign_tolerance * scale ||
                (previous_change < 1e-4 * scale && change >= previous_change);
    previous_change = change;
    Z = Z_next;
  }
  if (!converged) {
    result.status = CareStatus::kNotConverged;
    return result;
  }

  // W = sign(H) is -I on the stable subspace: (W + I) [I; P] = 0, i.e.
  // [W12; W22 + I] P = -[W11 + I; W21], solved in the least-squares sense (12 x 6).
  Eigen::Matrix<double, 12, 6> lhs;
  Eigen::Matrix<double, 12, 6> rhs;
  lhs << Z.topRightCorner<6, 6>(), Z.bottomRightCorner<6, 6>() + Matrix6d::Identity();
  rhs << Z.topLeftCorner<6, 6>() + Matrix6d::Identity(), Z.bottomLeftCorner<6, 6>();
  Matrix6d P_try = lhs.colPivHouseholderQr().solve(-rhs);
  P_try = 0.5 * (P_try + P_try.transpose());
  if (!P_try.allFinite()) {
    result.status = CareStatus::kSingular;
    return result;
  }

  result.status = newton_kleinman(A, G, Q, P_try, opt, result.newton_iterations);
  if (result.status != CareStatus::kOk) return result;
  result.status = accept(A, B, Q, R, P_try, opt, result);
  if (result.success()) P = P_try;
  return result;
}

CareResult solve_care_warm(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                           const Eigen::Matrix3d& R, Matrix6d& P, const CareOptions& opt) {
  CareResult result;
  Eigen::Matrix3d R_inv;
  if (!inputs_valid(A, B, Q, R, R_inv) || !P.allFinite()) {
    result.status = CareStatus::kInvalidInput;
    return result;
  }
  const Matrix6d G = B * R_inv * B.transpose();
  Matrix6d P_try = 0.5 * (P + P.transpose());
  result.status = newton_kleinman(A, G, Q, P_try, opt, result.newton_iterations);
  if (result.status != CareStatus::kOk) return result;
  result.status = accept(A, B, Q, R, P_try, opt, result);
  if (result.success()) P = P_try;
  return result;
}

}  // namespace swiftlet::control
