// Steps 5-6 of Algorithm 1, the pieces every line search shares: the barrier
// value, a trial point, the tiny step, the fallback step, and accept().
#include "solve_run.h"

#include <algorithm>

#include "step_length.h"

namespace formation::solver::internal {

double SolveRun::barrier_value(double f, const Eigen::VectorXd& s, const Eigen::VectorXd& sl,
                               const Eigen::VectorXd& su) const {
  return f - mu_ * (log_sum(s) + log_sum(sl) + log_sum(su));
}

bool SolveRun::evaluate_trial(const Eigen::VectorXd& x) {
  if (!data_.eval_functions(x, f_trial_, h_trial_, g_trial_)) return false;
  if (feasible_mode_) {
    if ((g_trial_.array() >= 0.0).any()) return false;  // would leave the feasible set
    s_trial_ = -g_trial_;
  }
  bound_slacks(x, data_.lower(), data_.upper(), data_.lower_index(), data_.upper_index(),
               sl_trial_, su_trial_);
  return true;
}

bool SolveRun::tiny_step(const Direction& d, double alpha_max, double alpha_d) {
  // Tiny step: the direction is below round-off relative to x. Take it
  // without a merit test and let μ decrease (Ipopt does the same).
  double relative_step = 0.0;
  for (int i = 0; i < n_; ++i)
    relative_step = std::max(relative_step, std::abs(d.dx[i]) / (1.0 + std::abs(it_.x[i])));
  for (int i = 0; i < mi_; ++i)
    relative_step = std::max(relative_step, std::abs(d.ds[i]) / (1.0 + std::abs(it_.s[i])));
  if (relative_step >= 10.0 * kEps) return false;
  x_trial_ = it_.x + alpha_max * d.dx;
  if (!evaluate_trial(x_trial_)) return false;
  accept(d, alpha_max, alpha_max, alpha_d);
  force_mu_decrease_ = true;
  return true;
}

double SolveRun::barrier_directional_derivative(const Direction& d) const {
  // Directional derivative of the barrier function along (Δx, Δs).
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  double dphi = data_.grad().dot(d.dx) - mu_ * (d.ds.array() / it_.s.array()).sum();
  for (int k = 0; k < nl_; ++k) dphi -= mu_ * d.dx[li[k]] / sl_[k];
  for (int k = 0; k < nu_; ++k) dphi += mu_ * d.dx[ui[k]] / su_[k];
  return dphi;
}

bool SolveRun::try_fallback_step() {
  // Safeguard when the merit line search stalls (nonconvexity, round-off):
  // take the largest step that lowers the paper's residual norm ‖F_μ‖²,
  // else a short step, so the iteration keeps moving. Repeated failures end
  // the solve with a numerical-error status.
  const Direction& d = dir_;
  const double alpha_max = max_primal_step(d, tau_);
  const double alpha_d = max_dual_step(d, tau_);
  const double phi0 = residual_norm_squared(it_, h_, g_);
  Iterate trial = it_;
  for (double alpha = alpha_max; alpha > 1e-4 * alpha_max; alpha *= 0.25) {
    trial.x = it_.x + alpha * d.dx;
    trial.s = it_.s + alpha * d.ds;
    trial.w = it_.w + alpha * d.dw;
    trial.lambda = it_.lambda + alpha_d * d.dlambda;
    trial.zl = it_.zl + alpha_d * d.dzl;
    trial.zu = it_.zu + alpha_d * d.dzu;
    if (!evaluate_trial(trial.x) || !data_.eval_first_derivatives(trial.x)) continue;
    if (residual_norm_squared(trial, h_trial_, g_trial_) < phi0) {
      accept(d, alpha, alpha, alpha_d);
      return true;
    }
  }
  // Restore derivatives at the current point.
  data_.eval_first_derivatives(it_.x);
  return false;
}

void SolveRun::accept(const Direction& d, double alpha_p, double alpha_s, double alpha_d) {
  last_alpha_p_ = alpha_p;
  last_alpha_d_ = alpha_d;
  it_.x += alpha_p * d.dx;
  it_.w += alpha_p * d.dw;
  it_.s += alpha_s * d.ds;
  if (feasible_mode_) it_.s = -g_trial_;
  it_.lambda += alpha_d * d.dlambda;
  it_.zl += alpha_d * d.dzl;
  it_.zu += alpha_d * d.dzu;
  // The trial point was evaluated at exactly this x.
  f_ = f_trial_;
  std::swap(h_, h_trial_);
  std::swap(g_, g_trial_);
  std::swap(sl_, sl_trial_);
  std::swap(su_, su_trial_);
  // Keep the multipliers within a factor κ_Σ of the central path (Ipopt eq. 16)
  // so Σ cannot drift arbitrarily far from the primal-dual Hessian.
  auto safeguard = [&](Eigen::VectorXd& z, const Eigen::VectorXd& s) {
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      z[i] = std::clamp(z[i], mu_ / (kMultiplierSafeguard * s[i]),
                        kMultiplierSafeguard * mu_ / s[i]);
    }
  };
  if (!feasible_mode_ && st_.stay_feasible && st_.merit != MeritFunction::kResidualNormSquared &&
      mi_ > 0 && (g_.array() < 0.0).all()) {
    feasible_mode_ = true;
    it_.s = -g_;
  }
  safeguard(it_.lambda, it_.s);
  safeguard(it_.zl, sl_);
  safeguard(it_.zu, su_);
}

std::optional<Stop> SolveRun::line_search_and_update() {
  const double ls_eval_before = data_.evaluation_seconds();
  const auto ls_start = Clock::now();
  const LineSearchOutcome outcome = st_.merit == MeritFunction::kFilter      ? line_search_filter()
                                    : st_.merit == MeritFunction::kL1Penalty ? line_search_l1()
                                                                             : line_search_paper();
  bool moved = outcome == LineSearchOutcome::kAccepted;
  if (!moved) {
    if (mehrotra_) {
      // The adaptive μ may have been too aggressive: continue monotone.
      mehrotra_ = false;
      mu_ = std::max(complementarity_average(), st_.tolerance / 10.0);
    }
    moved = try_fallback_step();
  }
  timings_.line_search_s += std::chrono::duration<double>(Clock::now() - ls_start).count() -
                            (data_.evaluation_seconds() - ls_eval_before);
  if (!moved) {
    line_search_failures_ += 1;
    if (infeasibility_stationary())
      return Stop{SolverStatus::kLocallyInfeasible, "line search failed at a point of minimal constraint violation"};
    if (line_search_failures_ >= kMaxConsecutiveLineSearchFailures)
      return Stop{SolverStatus::kNumericalError,
                  "the line search failed " + std::to_string(line_search_failures_) + " times in a row"};
    force_mu_decrease_ = true;
    iterations_ += 1;
    return std::nullopt;
  }
  line_search_failures_ = 0;
  iterations_ += 1;
  if (!data_.eval_first_derivatives(it_.x))
    return Stop{SolverStatus::kEvaluationError, "derivatives at an accepted point: " + data_.last_evaluation_error()};
  compute_dual_residual();
  return std::nullopt;
}

}  // namespace formation::solver::internal
