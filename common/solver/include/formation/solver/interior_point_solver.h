#pragma once
// The primal-dual Newton interior-point method of the seed paper's §4.2
// (Algorithm 1), made robust: reduced quasi-definite KKT system factorized
// by sparse LDL^T with inertia correction, fraction-to-boundary step rule,
// backtracking line search on a merit function, monotone or Mehrotra μ.
// See docs/solver.md for the exact system solved.

#include <memory>

#include "formation/solver/nlp_problem.h"
#include "formation/solver/result.h"
#include "formation/solver/settings.h"

namespace formation::solver {

class InteriorPointSolver {
 public:
  explicit InteriorPointSolver(SolverSettings settings = {});
  ~InteriorPointSolver();
  InteriorPointSolver(const InteriorPointSolver&) = delete;
  InteriorPointSolver& operator=(const InteriorPointSolver&) = delete;
  InteriorPointSolver(InteriorPointSolver&&) noexcept;
  InteriorPointSolver& operator=(InteriorPointSolver&&) noexcept;

  // Solves from the problem's initial point, or from warm_start when given
  // (the receding-horizon case: the previous solution shifted in time).
  // The symbolic factorization is kept and reused by later solves of
  // problems with the same sparsity patterns. Never throws for bad input:
  // the status and message say what is wrong.
  SolverResult solve(NlpProblem& problem, const PrimalDualPoint* warm_start = nullptr);

  const SolverSettings& settings() const { return settings_; }
  void set_settings(const SolverSettings& settings) { settings_ = settings; }

 private:
  struct Workspace;
  SolverSettings settings_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace formation::solver
