#pragma once
// Finite-difference check of an NlpProblem's first and second derivatives
// against its callbacks. Used by the solver's tests and the model's tests.

#include <string>
#include <vector>

#include "formation/solver/nlp_problem.h"

namespace formation::solver {

struct DerivativeCheckOptions {
  double step = 1e-6;           // central-difference step, scaled by max(1, |x_i|)
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-6;
  bool check_hessian = true;
  unsigned seed = 7;            // for the random multipliers of the Hessian check
};

struct DerivativeMismatch {
  std::string what;   // "gradient", "equality_jacobian", ...
  int row = 0;
  int col = 0;
  double analytic = 0.0;
  double finite_difference = 0.0;
};

struct DerivativeCheckReport {
  bool ok = true;
  std::string error;  // set when the problem could not be evaluated
  double max_relative_error = 0.0;
  std::vector<DerivativeMismatch> mismatches;  // first few, worst first
  std::string summary() const;
};

// Checks gradient, both Jacobians (dense comparison, so entries missing from
// the declared pattern are caught) and the Hessian of the Lagrangian with
// random multipliers, all at x.
DerivativeCheckReport check_derivatives(NlpProblem& problem, const Eigen::VectorXd& x,
                                        const DerivativeCheckOptions& options = {});

}  // namespace formation::solver
