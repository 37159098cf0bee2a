#pragma once
// Runs Ipopt (the peer solver of the benchmark) on the very same
// NlpProblem definitions our solver uses, through Ipopt's TNLP interface.

#include <memory>
#include <string>

#include "formation/solver/nlp_problem.h"
#include "formation/solver/result.h"

namespace formation::benchmark {

struct IpoptOutcome {
  bool solved = false;
  std::string status;
  int iterations = 0;
  double objective = 0.0;
  double seconds = 0.0;  // wall time of IpoptApplication::OptimizeTNLP
  Eigen::VectorXd x;
};

class IpoptRunner {
 public:
  // tolerance: Ipopt's `tol`. Everything else is Ipopt's default (MUMPS,
  // monotone μ, filter line search), output silenced.
  explicit IpoptRunner(double tolerance);
  ~IpoptRunner();
  IpoptRunner(const IpoptRunner&) = delete;
  IpoptRunner& operator=(const IpoptRunner&) = delete;

  // Cold start from the problem's initial point, or a primal-dual warm start
  // (Ipopt's warm_start_init_point) when `warm` is given.
  IpoptOutcome solve(solver::NlpProblem& problem, const solver::PrimalDualPoint* warm = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation::benchmark
