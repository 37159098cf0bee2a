// Step 5 as the paper states it: backtracking on the KKT residual norm.
#include "solve_run.h"

#include <algorithm>

#include "step_length.h"

namespace formation::solver::internal {

double SolveRun::residual_norm_squared(const Iterate& v, const Eigen::VectorXd& h,
                                       const Eigen::VectorXd& g) {
  // φ(v) = ‖F_μ(v)‖² of §4.2, with the derivatives currently in data_.
  Eigen::VectorXd rd = data_.grad();
  data_.add_jac_eq_transpose_times(v.w, rd);
  data_.add_jac_ineq_transpose_times(v.lambda, rd);
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  for (int k = 0; k < nl_; ++k) rd[li[k]] -= v.zl[k];
  for (int k = 0; k < nu_; ++k) rd[ui[k]] += v.zu[k];
  Eigen::VectorXd sl, su;
  bound_slacks(v.x, data_.lower(), data_.upper(), li, ui, sl, su);
  return rd.squaredNorm() + h.squaredNorm() + (g + v.s).squaredNorm() +
         (v.s.array() * v.lambda.array() - mu_).matrix().squaredNorm() +
         (sl.array() * v.zl.array() - mu_).matrix().squaredNorm() +
         (su.array() * v.zu.array() - mu_).matrix().squaredNorm();
}

SolveRun::LineSearchOutcome SolveRun::line_search_paper() {
  // The paper's Step 4–5: α_s = min(1, τ α̂_s), α_λ = min(1, τ α̂_λ) fixed,
  // α_u = α_w = α_p backtracked until φ(v + ΛΔv) <= φ(v) + β α_p ∇φᵀΔv,
  // where ∇φᵀΔv = −2φ(v) for the Newton direction.
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  const Direction& d = dir_;
  const double alpha_s = std::min(1.0, tau_ * fraction_to_boundary(it_.s, d.ds, 1.0));
  const double alpha_l = std::min({1.0, tau_ * fraction_to_boundary(it_.lambda, d.dlambda, 1.0),
                                   tau_ * fraction_to_boundary(it_.zl, d.dzl, 1.0),
                                   tau_ * fraction_to_boundary(it_.zu, d.dzu, 1.0)});
  const double alpha_max = fraction_to_bounds(sl_, su_, d.dx, li, ui, tau_);
  const double phi0 = residual_norm_squared(it_, h_, g_);
  Iterate trial = it_;
  trial.s = it_.s + alpha_s * d.ds;
  trial.lambda = it_.lambda + alpha_l * d.dlambda;
  trial.zl = it_.zl + alpha_l * d.dzl;
  trial.zu = it_.zu + alpha_l * d.dzu;
  double alpha = alpha_max;
  for (int k = 0; k < st_.max_backtracks; ++k, alpha *= st_.backtrack_factor) {
    trial.x = it_.x + alpha * d.dx;
    trial.w = it_.w + alpha * d.dw;
    if (!evaluate_trial(trial.x) || !data_.eval_first_derivatives(trial.x)) continue;
    const double phi = residual_norm_squared(trial, h_trial_, g_trial_);
    if (phi <= phi0 * (1.0 - 2.0 * st_.armijo_factor * alpha) + 10.0 * kEps * phi0) {
      accept(d, alpha, alpha_s, alpha_l);
      return LineSearchOutcome::kAccepted;
    }
  }
  return LineSearchOutcome::kFailed;
}

}  // namespace formation::solver::internal
