#pragma once
// What a solve returns: a status, the primal-dual solution and a report.

#include <Eigen/Core>
#include <string>

namespace formation::solver {

enum class SolverStatus {
  kSolved,             // scaled KKT error <= tolerance
  kAcceptable,         // <= acceptable_tolerance for acceptable_iterations in a row
  kMaxIterations,
  kTimeLimit,
  kLocallyInfeasible,  // converged to a stationary point of the infeasibility
  kDiverging,          // iterates or objective unbounded
  kNumericalError,     // line search or factorization could not make progress
  kEvaluationError,    // the problem's callbacks failed at the starting point
  kInvalidProblem,     // bad dimensions, patterns, bounds or settings
};

const char* to_string(SolverStatus status);
// True for kSolved and kAcceptable.
bool succeeded(SolverStatus status);

// A primal-dual point: the solution, or a warm start for the next solve.
struct PrimalDualPoint {
  Eigen::VectorXd x;
  Eigen::VectorXd eq_multipliers;     // w for h(x) = 0
  Eigen::VectorXd ineq_multipliers;   // λ >= 0 for g(x) <= 0
  Eigen::VectorXd slacks;             // s >= 0 with g(x) + s = 0
  Eigen::VectorXd lower_bound_multipliers;  // z_l >= 0, zero where x_l = -inf
  Eigen::VectorXd upper_bound_multipliers;  // z_u >= 0, zero where x_u = +inf
};

// Wall time per phase, seconds.
struct SolverTimings {
  double total_s = 0.0;
  double evaluation_s = 0.0;     // problem callbacks
  double symbolic_s = 0.0;       // AMD ordering + symbolic LDL^T (once per pattern)
  double factorization_s = 0.0;  // numeric LDL^T, inertia correction included
  double linear_solve_s = 0.0;   // triangular solves and iterative refinement
  double line_search_s = 0.0;    // merit evaluations and backtracking, callbacks excluded
};

struct SolverResult {
  SolverStatus status = SolverStatus::kInvalidProblem;
  std::string message;  // human-readable reason, always set
  PrimalDualPoint solution;
  double objective = 0.0;
  int iterations = 0;
  double primal_residual = 0.0;   // max(‖h‖∞, ‖max(g,0)‖∞, bound violation)
  double dual_residual = 0.0;     // ‖∇L‖∞ (unscaled)
  double complementarity = 0.0;   // max of s∘λ, (x−x_l)∘z_l, (x_u−x)∘z_u
  double kkt_error = 0.0;         // scaled error used for termination
  double final_mu = 0.0;
  int factorizations = 0;
  int inertia_corrections = 0;
  bool reused_symbolic = false;   // symbolic analysis came from a previous solve
  SolverTimings timings;

  // One line: status, iterations, objective, residuals, time.
  std::string brief_report() const;
};

}  // namespace formation::solver
