#include "formation/planning/solve_outcome.h"

namespace formation::planning {

bool plan_usable(const solver::SolverResult& r) {
  if (solver::succeeded(r.status)) return true;
  return (r.status == solver::SolverStatus::kMaxIterations || r.status == solver::SolverStatus::kTimeLimit ||
          r.status == solver::SolverStatus::kNumericalError) &&
         r.primal_residual < 1e-2;
}

SolveOutcome outcome_of(const solver::SolverResult& r) {
  if (solver::succeeded(r.status)) return SolveOutcome::kConverged;
  return plan_usable(r) ? SolveOutcome::kStoppedShort : SolveOutcome::kFailed;
}

std::optional<SolveOutcome> solve_outcome_from_wire(int value) {
  if (value < 0 || value > static_cast<int>(SolveOutcome::kFailed)) return std::nullopt;
  return static_cast<SolveOutcome>(value);
}

void count_solve(model::SolverStats& stats, double solve_ms, SolveOutcome outcome) {
  stats.solve_ms.push_back(solve_ms);
  if (outcome == SolveOutcome::kStoppedShort) ++stats.max_iter_hits;
  if (outcome == SolveOutcome::kFailed) ++stats.failures;
}

}  // namespace formation::planning
