#pragma once
// The problem as the solver sees it: dimensions, bounds with their finite
// index sets, the declared patterns, and the latest callback values. All
// callbacks go through here so they are timed and checked for NaN/inf.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "formation/solver/nlp_problem.h"

namespace formation::solver {

class ProblemData {
 public:
  explicit ProblemData(NlpProblem& problem) : problem_(problem) {}

  // Reads dimensions, bounds and patterns and validates them. On failure
  // returns false with a message naming what is wrong.
  bool setup(std::string* error);

  int n() const { return n_; }
  int m_eq() const { return m_eq_; }
  int m_ineq() const { return m_ineq_; }

  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  // Indices of variables with a finite lower / upper bound.
  const std::vector<int>& lower_index() const { return lower_index_; }
  const std::vector<int>& upper_index() const { return upper_index_; }

  const SparsityPattern& jac_eq_pattern() const { return jac_eq_pattern_; }
  const SparsityPattern& jac_ineq_pattern() const { return jac_ineq_pattern_; }
  const SparsityPattern& hess_pattern() const { return hess_pattern_; }

  // Function values only (trial points of the line search).
  bool eval_functions(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& h,
                      Eigen::VectorXd& g);
  // Gradient and both Jacobians at an accepted point.
  bool eval_first_derivatives(const Eigen::VectorXd& x);
  bool eval_hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& w,
                    const Eigen::VectorXd& lambda);

  const Eigen::VectorXd& grad() const { return grad_; }
  const Eigen::VectorXd& jac_eq_values() const { return jac_eq_values_; }
  const Eigen::VectorXd& jac_ineq_values() const { return jac_ineq_values_; }
  const Eigen::VectorXd& hess_values() const { return hess_values_; }

  // out += J_eq^T y, out += J_ineq^T y, out = J_eq d, out = J_ineq d.
  void add_jac_eq_transpose_times(const Eigen::VectorXd& y, Eigen::VectorXd& out) const;
  void add_jac_ineq_transpose_times(const Eigen::VectorXd& y, Eigen::VectorXd& out) const;
  // out = H d, with H the last evaluated Hessian of the Lagrangian.
  void hess_times(const Eigen::VectorXd& d, Eigen::VectorXd& out) const;

  double evaluation_seconds() const { return evaluation_s_; }
  const std::string& last_evaluation_error() const { return evaluation_error_; }

  NlpProblem& problem() { return problem_; }

 private:
  bool check_finite(const Eigen::VectorXd& v, const char* what);

  NlpProblem& problem_;
  int n_ = 0, m_eq_ = 0, m_ineq_ = 0;
  Eigen::VectorXd lower_, upper_;
  std::vector<int> lower_index_, upper_index_;
  SparsityPattern jac_eq_pattern_, jac_ineq_pattern_, hess_pattern_;
  Eigen::VectorXd grad_, jac_eq_values_, jac_ineq_values_, hess_values_;
  double evaluation_s_ = 0.0;
  std::string evaluation_error_;
};

}  // namespace formation::solver
