// Step 5 with an exact ℓ1 penalty merit function.
#include "solve_run.h"

#include <algorithm>

#include "step_length.h"

namespace formation::solver::internal {

SolveRun::LineSearchOutcome SolveRun::line_search_l1() {
  const Direction& d = dir_;
  const double alpha_max = max_primal_step(d, tau_);
  const double alpha_d = max_dual_step(d, tau_);
  last_alpha_max_ = alpha_max;

  if (tiny_step(d, alpha_max, alpha_d)) return LineSearchOutcome::kAccepted;

  const double theta = theta_of(h_, g_, it_.s);
  const double dphi = barrier_directional_derivative(d);
  if (theta > 0.0) {
    // ν >= (∇φᵀΔ + ½ ΔᵀWΔ) / ((1 − ρ) θ) makes Δ a descent direction of the
    // ℓ1 merit (Nocedal & Wright, eq. 18.36).
    data_.hess_times(d.dx, work_n_);
    double curvature = d.dx.dot(work_n_) + delta_w_ * d.dx.squaredNorm() +
                       d.dx.dot(primal_diag_.cwiseProduct(d.dx)) +
                       (d.ds.array().square() * it_.lambda.array() / it_.s.array()).sum();
    double required = (dphi + 0.5 * std::max(0.0, curvature)) / ((1.0 - kPenaltyRho) * theta);
    // An exact penalty also needs ν > ‖y‖∞ for the new multiplier estimates,
    // otherwise the merit may prefer violating constraints to the objective.
    if (me_ > 0) required = std::max(required, (it_.w + d.dw).lpNorm<Eigen::Infinity>());
    if (mi_ > 0) required = std::max(required, (it_.lambda + d.dlambda).lpNorm<Eigen::Infinity>());
    if (penalty_ < required) penalty_ = std::max(1.1 * required, penalty_ + 1e-8);
  }
  const double slope = dphi - penalty_ * theta;
  const double merit0 = barrier_value(f_, it_.s, sl_, su_) + penalty_ * theta;
  auto merit_at_trial = [&](const Eigen::VectorXd& s_trial) {
    return barrier_value(f_trial_, s_trial, sl_trial_, su_trial_) +
           penalty_ * theta_of(h_trial_, g_trial_, s_trial);
  };
  auto armijo = [&](double merit, double alpha) {
    return merit <= merit0 + st_.armijo_factor * alpha * std::min(slope, 0.0) +
                        10.0 * kEps * std::max(1.0, std::abs(merit0));
  };

  double alpha = alpha_max;
  for (int trial = 0; trial < st_.max_backtracks; ++trial, alpha *= st_.backtrack_factor) {
    x_trial_ = it_.x + alpha * d.dx;
    s_trial_ = it_.s + alpha * d.ds;
    if (!evaluate_trial(x_trial_)) continue;  // NaN or failed callback: shorten the step
    const double merit = merit_at_trial(s_trial_);
    if (armijo(merit, alpha)) {
      accept(d, alpha, alpha, alpha_d);
      return LineSearchOutcome::kAccepted;
    }
    const double theta_trial = theta_of(h_trial_, g_trial_, s_trial_);
    if (trial == 0 && st_.second_order_correction && theta_trial >= theta && theta > 0.0) {
      // Second-order correction against the Maratos effect: re-solve with the
      // constraint residual at the trial point, same factorization.
      Eigen::VectorXd c_eq = alpha * h_ + h_trial_;
      Eigen::VectorXd c_ineq = alpha * (g_ + it_.s) + (g_trial_ + s_trial_);
      solve_for_direction(mu_, nullptr, nullptr, nullptr, c_eq, c_ineq, dir_aux_);
      const double alpha_soc = max_primal_step(dir_aux_, tau_);
      x_trial_ = it_.x + alpha_soc * dir_aux_.dx;
      s_trial_ = it_.s + alpha_soc * dir_aux_.ds;
      if (evaluate_trial(x_trial_) && armijo(merit_at_trial(s_trial_), alpha)) {
        accept(dir_aux_, alpha_soc, alpha_soc, max_dual_step(dir_aux_, tau_));
        return LineSearchOutcome::kAccepted;
      }
    }
  }
  return LineSearchOutcome::kFailed;
}

}  // namespace formation::solver::internal
