// SPDX-License-Identifier: Apache-2.0
// Continuous-time algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0 (E.10) for the
// 6-state body-rate/torque model of E.7. Cold start: matrix-sign iteration on the 12x12
// Hamiltonian, polished by Newton–Kleinman. Warm start: Newton–Kleinman from the previous P, the
// continuous-time counterpart of E.3.2's warm-started value iteration. No heap, no exceptions.
//
// Why these methods: the sign iteration needs only 12x12 LU inverses (fixed-size, no workspace,
// no Schur reordering) and converges quadratically from any start once determinant-scaled, so a
// cold solve is 6-10 inversions. Newton–Kleinman converges quadratically from any stabilizing P, so
// a P from a nearby morphology needs 2–4 Lyapunov solves; each Lyapunov solve is a 21x21 linear
// system in the upper triangle of P (symmetry halves the 36 unknowns). It also corrects the
// rounding of the sign iteration, so the cold result meets the same residual as the warm one.
#pragma once
#include <limits>

#include <Eigen/Core>

namespace swiftlet::control {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;

enum class CareStatus {
  kOk = 0,
  kInvalidInput,     // non-finite entries, R not positive definite
  kSingular,         // singular Hamiltonian iterate or Lyapunov operator (e.g. unstabilizable)
  kNotConverged,     // iteration budget exhausted
  kNotStabilizing,   // P not positive definite or residual too large (e.g. warm start too far)
};

const char* to_string(CareStatus s);

struct CareOptions {
  int max_sign_iterations = 50;
  double sign_tolerance = 1e-10;  // relative 1-norm change of the sign iterate
  int max_newton_iterations = 20;
  double newton_tolerance = 1e-11;  // relative Frobenius change of P (measured or extrapolated)
  double max_relative_residual = 1e-8;  // accepted ||CARE(P)||_F / ||Q||_F
};

struct CareResult {
  CareStatus status = CareStatus::kNotConverged;
  int sign_iterations = 0;
  int newton_iterations = 0;
  double relative_residual = std::numeric_limits<double>::infinity();  // ||CARE(P)||_F/||Q||_F
  bool success() const { return status == CareStatus::kOk; }
  int iterations() const { return sign_iterations + newton_iterations; }
};

// ||A^T P + P A - P B R^-1 B^T P + Q||_F / ||Q||_F.
double care_relative_residual(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                              const Eigen::Matrix3d& R, const Matrix6d& P);

// Solves from scratch. P is written only on success.
CareResult solve_care_cold(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                           const Eigen::Matrix3d& R, Matrix6d& P, const CareOptions& opt = {});

// Newton–Kleinman from the P passed in (must stabilize A - B R^-1 B^T P, e.g. the solution for a
// nearby morphology). P is overwritten only on success; on failure call solve_care_cold.
CareResult solve_care_warm(const Matrix6d& A, const Matrix63d& B, const Matrix6d& Q,
                           const Eigen::Matrix3d& R, Matrix6d& P, const CareOptions& opt = {});

}  // namespace swiftlet::control
