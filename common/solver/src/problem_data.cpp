#include "problem_data.h"

#include <cmath>

#include "scoped_timer.h"

namespace formation::solver {
namespace {

bool check_pattern(const SparsityPattern& p, int rows, int cols, bool lower_triangle,
                   const char* name, std::string* error) {
  if (p.rows.size() != p.cols.size()) {
    *error = std::string(name) + " pattern: rows and cols have different lengths";
    return false;
  }
  for (size_t k = 0; k < p.rows.size(); ++k) {
    const int r = p.rows[k], c = p.cols[k];
    if (r < 0 || r >= rows || c < 0 || c >= cols) {
      *error = std::string(name) + " pattern entry " + std::to_string(k) + " = (" +
               std::to_string(r) + ", " + std::to_string(c) + ") is outside " +
               std::to_string(rows) + " x " + std::to_string(cols);
      return false;
    }
    if (lower_triangle && r < c) {
      *error = std::string(name) + " pattern entry " + std::to_string(k) + " = (" +
               std::to_string(r) + ", " + std::to_string(c) +
               ") is above the diagonal; give the lower triangle only";
      return false;
    }
  }
  return true;
}

}  // namespace

bool ProblemData::setup(std::string* error) {
  const ProblemDimensions dims = problem_.dimensions();
  n_ = dims.num_variables;
  m_eq_ = dims.num_equalities;
  m_ineq_ = dims.num_inequalities;
  if (n_ <= 0 || m_eq_ < 0 || m_ineq_ < 0) {
    *error = "invalid dimensions: n = " + std::to_string(n_) + ", m_eq = " +
             std::to_string(m_eq_) + ", m_ineq = " + std::to_string(m_ineq_);
    return false;
  }
  lower_.setConstant(n_, -kInfinity);
  upper_.setConstant(n_, kInfinity);
  problem_.variable_bounds(lower_, upper_);
  lower_index_.clear();
  upper_index_.clear();
  for (int i = 0; i < n_; ++i) {
    const double l = lower_[i], u = upper_[i];
    if (std::isnan(l) || std::isnan(u) || l == kInfinity || u == -kInfinity) {
      *error = "bound of x[" + std::to_string(i) + "] is NaN or infinite on the wrong side";
      return false;
    }
    if (l > u) {
      *error = "x[" + std::to_string(i) + "] has lower bound " + std::to_string(l) +
               " > upper bound " + std::to_string(u);
      return false;
    }
    if (l == u) {
      // An interior-point method needs a nonempty interior: relax a fixed
      // variable's bounds by a tiny relative amount (as Ipopt's
      // bound_relax_factor does); documented in docs/solver.md.
      const double relax = 1e-8 * std::max(1.0, std::abs(l));
      lower_[i] = l - relax;
      upper_[i] = u + relax;
    }
    if (std::isfinite(lower_[i])) lower_index_.push_back(i);
    if (std::isfinite(upper_[i])) upper_index_.push_back(i);
  }
  jac_eq_pattern_ = problem_.equality_jacobian_pattern();
  jac_ineq_pattern_ = problem_.inequality_jacobian_pattern();
  hess_pattern_ = problem_.hessian_pattern();
  if (!check_pattern(jac_eq_pattern_, m_eq_, n_, false, "equality Jacobian", error) ||
      !check_pattern(jac_ineq_pattern_, m_ineq_, n_, false, "inequality Jacobian", error) ||
      !check_pattern(hess_pattern_, n_, n_, true, "Hessian", error)) {
    return false;
  }
  grad_.setZero(n_);
  jac_eq_values_.setZero(jac_eq_pattern_.nonzeros());
  jac_ineq_values_.setZero(jac_ineq_pattern_.nonzeros());
  hess_values_.setZero(hess_pattern_.nonzeros());
  evaluation_s_ = 0.0;
  return true;
}

bool ProblemData::check_finite(const Eigen::VectorXd& v, const char* what) {
  if (v.allFinite()) return true;
  evaluation_error_ = std::string(what) + " returned NaN or inf";
  return false;
}

bool ProblemData::eval_functions(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& h,
                                 Eigen::VectorXd& g) {
  ScopedTimer timer(evaluation_s_);
  if (!problem_.objective(x, f)) {
    evaluation_error_ = "objective callback failed";
    return false;
  }
  if (!std::isfinite(f)) {
    evaluation_error_ = "objective returned NaN or inf";
    return false;
  }
  h.resize(m_eq_);
  g.resize(m_ineq_);
  if (m_eq_ > 0 && !problem_.equalities(x, h)) {
    evaluation_error_ = "equality constraint callback failed";
    return false;
  }
  if (m_ineq_ > 0 && !problem_.inequalities(x, g)) {
    evaluation_error_ = "inequality constraint callback failed";
    return false;
  }
  return check_finite(h, "equality constraints") && check_finite(g, "inequality constraints");
}

bool ProblemData::eval_first_derivatives(const Eigen::VectorXd& x) {
  ScopedTimer timer(evaluation_s_);
  if (!problem_.gradient(x, grad_)) {
    evaluation_error_ = "gradient callback failed";
    return false;
  }
  if (jac_eq_values_.size() > 0 && !problem_.equality_jacobian(x, jac_eq_values_)) {
    evaluation_error_ = "equality Jacobian callback failed";
    return false;
  }
  if (jac_ineq_values_.size() > 0 && !problem_.inequality_jacobian(x, jac_ineq_values_)) {
    evaluation_error_ = "inequality Jacobian callback failed";
    return false;
  }
  return check_finite(grad_, "gradient") && check_finite(jac_eq_values_, "equality Jacobian") &&
         check_finite(jac_ineq_values_, "inequality Jacobian");
}

bool ProblemData::eval_hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& w,
                               const Eigen::VectorXd& lambda) {
  ScopedTimer timer(evaluation_s_);
  if (hess_values_.size() == 0) return true;
  if (!problem_.hessian(x, 1.0, w, lambda, hess_values_)) {
    evaluation_error_ = "Hessian callback failed";
    return false;
  }
  return check_finite(hess_values_, "Hessian");
}

void ProblemData::add_jac_eq_transpose_times(const Eigen::VectorXd& y,
                                             Eigen::VectorXd& out) const {
  const auto& p = jac_eq_pattern_;
  for (int k = 0; k < p.nonzeros(); ++k) out[p.cols[k]] += jac_eq_values_[k] * y[p.rows[k]];
}

void ProblemData::add_jac_ineq_transpose_times(const Eigen::VectorXd& y,
                                               Eigen::VectorXd& out) const {
  const auto& p = jac_ineq_pattern_;
  for (int k = 0; k < p.nonzeros(); ++k) out[p.cols[k]] += jac_ineq_values_[k] * y[p.rows[k]];
}

void ProblemData::hess_times(const Eigen::VectorXd& d, Eigen::VectorXd& out) const {
  out.setZero(n_);
  const auto& p = hess_pattern_;
  for (int k = 0; k < p.nonzeros(); ++k) {
    const int r = p.rows[k], c = p.cols[k];
    out[r] += hess_values_[k] * d[c];
    if (r != c) out[c] += hess_values_[k] * d[r];
  }
}

}  // namespace formation::solver
