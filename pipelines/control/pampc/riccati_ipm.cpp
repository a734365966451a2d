// SPDX-License-Identifier: Apache-2.0
// Status names and the one compiled instance of the PAMPC QP solver (10 states, 4 inputs, N = 20).
#include "pipelines/control/pampc/riccati_ipm.hpp"

namespace swiftlet::control::pampc {

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kNumericalFailure: return "numerical_failure";
    case QpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

template class RiccatiIpm<10, 4, 20>;

}  // namespace swiftlet::control::pampc
