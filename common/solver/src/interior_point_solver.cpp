// Algorithm 1 of the seed paper (§4.2), step by step (solve_run.h says
// which file holds each):
//   Step 0  initial point with (λ, s) > 0          -> initialize()
//   Step 1  convergence test                        -> check_termination()
//   Step 2  choose μ_k                              -> update_barrier_monotone() / Mehrotra in compute_step()
//   Step 3  solve F'_μ(v) Δv = −F_μ(v)              -> compute_step() on the reduced KKT system
//   Step 4  α̂_s, α̂_λ (distance to the boundary)     -> max_primal_step() / max_dual_step()
//   Step 5  backtracking on a merit function        -> line_search_filter() (the default),
//                                                      line_search_l1(), line_search_paper()
//   Step 6  v ← v + Λ Δv                            -> accept()
// docs/solver.md gives the equations and where they depart from the paper.

#include "formation/solver/interior_point_solver.h"

#include <chrono>
#include <cstdio>
#include <string>

#include "scoped_timer.h"
#include "solve_run.h"

namespace formation::solver {

struct InteriorPointSolver::Workspace {
  KktSystem kkt;
};

namespace internal {

SolverResult SolveRun::run(const PrimalDualPoint* warm_start, bool reused_symbolic,
                           double symbolic_s) {
  const auto start = Clock::now();
  SolverResult result;
  result.reused_symbolic = reused_symbolic;
  timings_.symbolic_s = symbolic_s;
  auto finish = [&](Stop stop) {
    result.status = stop.status;
    result.message = std::move(stop.message);
    fill_result(result);
    result.timings = timings_;
    result.timings.evaluation_s = data_.evaluation_seconds();
    result.timings.total_s =
        std::chrono::duration<double>(Clock::now() - start).count() + symbolic_s;
    return result;
  };

  // Step 0: the initial point.
  std::string error;
  const StartStatus started = initialize(warm_start, &error);
  if (started != StartStatus::kReady)
    return finish({started == StartStatus::kInvalid ? SolverStatus::kInvalidProblem : SolverStatus::kEvaluationError,
                   error});
  for (;;) {
    // Step 1: convergence test on the unperturbed (μ = 0) KKT conditions.
    double error0 = 0.0;
    if (auto stop = check_termination(start, error0)) return finish(std::move(*stop));
    if (st_.print_level > 0) print_iteration(error0);
    // Step 2: barrier parameter (Mehrotra's adaptive μ is chosen in Step 3).
    if (!mehrotra_) update_barrier_monotone();
    // Step 3: Newton direction from the reduced KKT system.
    if (!compute_step(&error)) return finish({SolverStatus::kNumericalError, error});
    // Steps 4–6: step lengths, line search, update.
    if (auto stop = line_search_and_update()) return finish(std::move(*stop));
  }
}

}  // namespace internal

using internal::SolveRun;

InteriorPointSolver::InteriorPointSolver(SolverSettings settings)
    : settings_(settings), workspace_(std::make_unique<Workspace>()) {}
InteriorPointSolver::~InteriorPointSolver() = default;
InteriorPointSolver::InteriorPointSolver(InteriorPointSolver&&) noexcept = default;
InteriorPointSolver& InteriorPointSolver::operator=(InteriorPointSolver&&) noexcept = default;

SolverResult InteriorPointSolver::solve(NlpProblem& problem, const PrimalDualPoint* warm_start) {
  SolverResult invalid;
  invalid.status = SolverStatus::kInvalidProblem;
  std::string error;
  if (!settings_.validate(&error)) {
    invalid.message = error;
    return invalid;
  }
  ProblemData data(problem);
  if (!data.setup(&error)) {
    invalid.message = error;
    return invalid;
  }
  double symbolic_s = 0.0;
  const bool reuse = workspace_->kkt.matches(data);
  if (!reuse) {
    ScopedTimer timer(symbolic_s);
    if (!workspace_->kkt.setup(data, &error)) {
      invalid.status = SolverStatus::kNumericalError;
      invalid.message = error;
      return invalid;
    }
  }
  SolveRun run(settings_, data, workspace_->kkt);
  return run.run(warm_start, reuse, symbolic_s);
}

}  // namespace formation::solver
