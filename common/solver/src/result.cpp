#include "formation/solver/result.h"

#include <cstdio>

namespace formation::solver {

const char* to_string(SolverStatus status) {
  switch (status) {
    case SolverStatus::kSolved: return "solved";
    case SolverStatus::kAcceptable: return "acceptable";
    case SolverStatus::kMaxIterations: return "max_iterations";
    case SolverStatus::kTimeLimit: return "time_limit";
    case SolverStatus::kLocallyInfeasible: return "locally_infeasible";
    case SolverStatus::kDiverging: return "diverging";
    case SolverStatus::kNumericalError: return "numerical_error";
    case SolverStatus::kEvaluationError: return "evaluation_error";
    case SolverStatus::kInvalidProblem: return "invalid_problem";
  }
  return "unknown";
}

bool succeeded(SolverStatus status) {
  return status == SolverStatus::kSolved || status == SolverStatus::kAcceptable;
}

std::string SolverResult::brief_report() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%s in %d it, f = %.10g, primal %.2e, dual %.2e, compl %.2e, %.3f ms",
                to_string(status), iterations, objective, primal_residual, dual_residual,
                complementarity, timings.total_s * 1e3);
  std::string out(buffer);
  if (!succeeded(status) && !message.empty()) out += " (" + message + ")";
  return out;
}

}  // namespace formation::solver
