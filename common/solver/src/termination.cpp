// Step 1 of Algorithm 1: the optimality error, the constraint violation and
// the test for a locally infeasible point; and the result of a run.
#include "solve_run.h"

#include <algorithm>
#include <cstdio>

namespace formation::solver::internal {

void SolveRun::compute_dual_residual() {
  // ∇_x L = ∇f + J_hᵀ w + J_gᵀ λ − z_l + z_u
  rd_ = data_.grad();
  data_.add_jac_eq_transpose_times(it_.w, rd_);
  data_.add_jac_ineq_transpose_times(it_.lambda, rd_);
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  for (int k = 0; k < nl_; ++k) rd_[li[k]] -= it_.zl[k];
  for (int k = 0; k < nu_; ++k) rd_[ui[k]] += it_.zu[k];
}

double SolveRun::complementarity_average() const {
  const int pairs = complementarity_pairs();
  if (pairs == 0) return 0.0;
  return (it_.s.dot(it_.lambda) + sl_.dot(it_.zl) + su_.dot(it_.zu)) / pairs;
}

// Ipopt's scaled optimality error E_μ (Wächter & Biegler 2006, eq. 5).
double SolveRun::kkt_error(double mu) const {
  const int multipliers = me_ + mi_ + nl_ + nu_;
  const double mult_sum = it_.w.lpNorm<1>() + it_.lambda.lpNorm<1>() + it_.zl.lpNorm<1>() +
                          it_.zu.lpNorm<1>();
  const double s_d =
      multipliers > 0 ? std::max(kScaleMax, mult_sum / multipliers) / kScaleMax : 1.0;
  const int pairs = complementarity_pairs();
  const double compl_sum = it_.lambda.lpNorm<1>() + it_.zl.lpNorm<1>() + it_.zu.lpNorm<1>();
  const double s_c = pairs > 0 ? std::max(kScaleMax, compl_sum / pairs) / kScaleMax : 1.0;

  const double dual = rd_.size() ? rd_.lpNorm<Eigen::Infinity>() : 0.0;
  double primal = me_ ? h_.lpNorm<Eigen::Infinity>() : 0.0;
  for (int i = 0; i < mi_; ++i) primal = std::max(primal, std::abs(g_[i] + it_.s[i]));
  double compl_err = 0.0;
  for (int i = 0; i < mi_; ++i) compl_err = std::max(compl_err, std::abs(it_.s[i] * it_.lambda[i] - mu));
  for (int k = 0; k < nl_; ++k) compl_err = std::max(compl_err, std::abs(sl_[k] * it_.zl[k] - mu));
  for (int k = 0; k < nu_; ++k) compl_err = std::max(compl_err, std::abs(su_[k] * it_.zu[k] - mu));
  return std::max({dual / s_d, primal, compl_err / s_c});
}

double SolveRun::constraint_violation() const {
  double v = me_ ? h_.lpNorm<Eigen::Infinity>() : 0.0;
  if (mi_) v = std::max(v, g_.maxCoeff());
  return std::max(v, 0.0);
}

bool SolveRun::infeasibility_stationary() const {
  // A point where the constraints are violated but the violation cannot be
  // reduced to first order: ∇(½‖[h; g₊]‖²) = J_hᵀh + J_gᵀg₊ ≈ 0, projected
  // onto the bounds that are (nearly) active.
  Eigen::VectorXd gplus = g_.cwiseMax(0.0);
  const double violation = std::max(me_ ? h_.lpNorm<Eigen::Infinity>() : 0.0,
                                    mi_ ? gplus.lpNorm<Eigen::Infinity>() : 0.0);
  if (violation <= std::max(100.0 * st_.tolerance, 1e-6)) return false;
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(n_);
  data_.add_jac_eq_transpose_times(h_, grad);
  data_.add_jac_ineq_transpose_times(gplus, grad);
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  for (int k = 0; k < nl_; ++k) {
    const int i = li[k];
    // A bound counts as active when its multiplier exceeds its slack (a
    // scale-free active-set guess) or it is within round-off of the bound.
    const bool active = it_.zl[k] > sl_[k] || sl_[k] <= 1e-6 * (1.0 + std::abs(data_.lower()[i]));
    if (active && grad[i] > 0.0) grad[i] = 0.0;
  }
  for (int k = 0; k < nu_; ++k) {
    const int i = ui[k];
    const bool active = it_.zu[k] > su_[k] || su_[k] <= 1e-6 * (1.0 + std::abs(data_.upper()[i]));
    if (active && grad[i] < 0.0) grad[i] = 0.0;
  }
  double jac_scale = 1.0;
  if (data_.jac_eq_values().size())
    jac_scale = std::max(jac_scale, data_.jac_eq_values().lpNorm<Eigen::Infinity>());
  if (data_.jac_ineq_values().size())
    jac_scale = std::max(jac_scale, data_.jac_ineq_values().lpNorm<Eigen::Infinity>());
  const double norm_c = std::sqrt(h_.squaredNorm() + gplus.squaredNorm());
  return grad.lpNorm<Eigen::Infinity>() <= 1e-6 * jac_scale * norm_c;
}

void SolveRun::fill_result(SolverResult& r) const {
  if (!initialized_) return;  // failed before an iterate existed: no solution to report
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  r.solution.x = it_.x;
  r.solution.eq_multipliers = it_.w;
  r.solution.ineq_multipliers = it_.lambda;
  r.solution.slacks = it_.s;
  r.solution.lower_bound_multipliers.setZero(n_);
  r.solution.upper_bound_multipliers.setZero(n_);
  for (int k = 0; k < nl_; ++k) r.solution.lower_bound_multipliers[li[k]] = it_.zl[k];
  for (int k = 0; k < nu_; ++k) r.solution.upper_bound_multipliers[ui[k]] = it_.zu[k];
  r.objective = f_;
  r.iterations = iterations_;
  double primal = me_ ? h_.lpNorm<Eigen::Infinity>() : 0.0;
  for (int i = 0; i < mi_; ++i) primal = std::max(primal, g_[i]);
  for (int k = 0; k < nl_; ++k) primal = std::max(primal, -sl_[k]);
  for (int k = 0; k < nu_; ++k) primal = std::max(primal, -su_[k]);
  r.primal_residual = primal;
  r.dual_residual = rd_.size() ? rd_.lpNorm<Eigen::Infinity>() : 0.0;
  double compl_max = 0.0;
  for (int i = 0; i < mi_; ++i) compl_max = std::max(compl_max, it_.s[i] * it_.lambda[i]);
  for (int k = 0; k < nl_; ++k) compl_max = std::max(compl_max, sl_[k] * it_.zl[k]);
  for (int k = 0; k < nu_; ++k) compl_max = std::max(compl_max, su_[k] * it_.zu[k]);
  r.complementarity = compl_max;
  r.kkt_error = rd_.size() ? kkt_error(0.0) : 0.0;
  r.final_mu = mu_;
  r.factorizations = factorizations_;
  r.inertia_corrections = inertia_corrections_;
}

std::optional<Stop> SolveRun::check_termination(Clock::time_point start, double& error0) {
  error0 = kkt_error(0.0);
  if (error0 <= st_.tolerance) return Stop{SolverStatus::kSolved, "converged"};
  acceptable_streak_ = error0 <= st_.acceptable_tolerance ? acceptable_streak_ + 1 : 0;
  if (acceptable_streak_ >= st_.acceptable_iterations)
    return Stop{SolverStatus::kAcceptable, "converged to the acceptable tolerance"};
  if (it_.x.lpNorm<Eigen::Infinity>() > st_.diverging_iterate_norm || f_ < -1e20)
    return Stop{SolverStatus::kDiverging, "iterates diverge: the problem may be unbounded"};
  // Locally infeasible: stationary for the constraint violation over
  // several iterations, and the violation no longer decreasing.
  const double violation = constraint_violation();
  if (infeasibility_stationary()) {
    if (infeasible_streak_++ == 0) streak_violation_ = violation;
  } else {
    infeasible_streak_ = 0;
  }
  if (infeasible_streak_ >= kInfeasibleStreak) {
    if (violation >= 0.99 * streak_violation_)
      return Stop{SolverStatus::kLocallyInfeasible, "converged to a point of minimal constraint violation"};
    infeasible_streak_ = 0;
  }
  if (iterations_ >= st_.max_iterations)
    return Stop{SolverStatus::kMaxIterations, "reached max_iterations = " + std::to_string(st_.max_iterations)};
  if (st_.max_wall_time_s > 0.0 &&
      std::chrono::duration<double>(Clock::now() - start).count() > st_.max_wall_time_s)
    return Stop{SolverStatus::kTimeLimit, "reached the wall-time limit"};
  return std::nullopt;
}

void SolveRun::print_iteration(double error0) const {
  std::fprintf(stderr,
               "it %4d  f %+.8e  err %.2e  inf_pr %.2e  inf_du %.2e  mu %.1e  nu %.1e  dw %.1e  "
               "a_p %.1e (max %.1e)  a_d %.1e%s\n",
               iterations_, f_, error0,
               std::max(h_.size() ? h_.lpNorm<Eigen::Infinity>() : 0.0,
                        g_.size() ? (g_ + it_.s).lpNorm<Eigen::Infinity>() : 0.0),
               rd_.lpNorm<Eigen::Infinity>(), mu_, penalty_, delta_w_, last_alpha_p_, last_alpha_max_,
               last_alpha_d_, feasible_mode_ ? "  feasible" : "");
}

}  // namespace formation::solver::internal
