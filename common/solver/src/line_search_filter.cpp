// Step 5, the default line search: Ipopt's filter on the barrier problem.
#include "solve_run.h"

#include <algorithm>

#include "step_length.h"

namespace formation::solver::internal {

SolveRun::LineSearchOutcome SolveRun::line_search_filter() {
  // Ipopt's filter line search (Wächter & Biegler 2006, §2.3) on the
  // barrier problem: a trial point is acceptable if the filter does not
  // dominate it and it either improves θ = ‖h‖₁ + ‖g + s‖₁ or the barrier
  // function φ enough; where the step is a descent step for φ and θ is
  // small (the switching condition) it must pass an Armijo test instead.
  constexpr double kGammaTheta = 1e-5, kGammaPhi = 1e-8, kDelta = 1.0;
  constexpr double kSTheta = 1.1, kSPhi = 2.3, kEta = 1e-4, kGammaAlpha = 0.05;
  const Direction& d = dir_;
  const double alpha_max = max_primal_step(d, tau_);
  const double alpha_d = max_dual_step(d, tau_);
  last_alpha_max_ = alpha_max;
  if (tiny_step(d, alpha_max, alpha_d)) return LineSearchOutcome::kAccepted;

  const double theta = theta_of(h_, g_, it_.s);
  const double phi = barrier_value(f_, it_.s, sl_, su_);
  if (theta_max_ < 0.0) {
    theta_max_ = 1e4 * std::max(1.0, theta);
    theta_min_ = 1e-4 * std::max(1.0, theta);
  }
  if (filter_mu_ != mu_) {
    filter_.clear();
    filter_mu_ = mu_;
  }
  const double dphi = barrier_directional_derivative(d);
  double alpha_min = kGammaAlpha * kGammaTheta;
  if (dphi < 0.0) {
    alpha_min = kGammaAlpha * std::min({kGammaTheta, kGammaPhi * theta / -dphi,
                                        kDelta * std::pow(theta, kSTheta) / std::pow(-dphi, kSPhi)});
  }
  alpha_min = std::min(alpha_min, alpha_max);

  const auto in_filter = [&](double th, double ph) {
    for (const auto& [ft, fp] : filter_)
      if (th >= ft && ph >= fp) return true;
    return false;
  };
  // Returns 0 when rejected, 1 for an f-type (Armijo) step, 2 for an h-type step.
  const auto acceptable = [&](double th, double ph, double alpha) -> int {
    if (!std::isfinite(th) || !std::isfinite(ph) || th > theta_max_) return 0;
    if (in_filter(th, ph)) return 0;
    const bool switching =
        dphi < 0.0 && alpha * std::pow(-dphi, kSPhi) > kDelta * std::pow(theta, kSTheta);
    const double tol = 10.0 * kEps * std::max(1.0, std::abs(phi));
    if (switching && theta <= theta_min_) return ph <= phi + kEta * alpha * dphi + tol ? 1 : 0;
    if (th <= (1.0 - kGammaTheta) * theta || ph <= phi - kGammaPhi * theta + tol) return 2;
    return 0;
  };
  const auto finish_step = [&](int kind) {
    if (kind == 2) {
      // Augment the filter with the current point's envelope.
      const double ft = (1.0 - kGammaTheta) * theta, fp = phi - kGammaPhi * theta;
      std::erase_if(filter_, [&](const auto& e) { return e.first >= ft && e.second >= fp; });
      filter_.emplace_back(ft, fp);
    }
  };

  for (double alpha = alpha_max; alpha >= alpha_min; alpha *= st_.backtrack_factor) {
    x_trial_ = it_.x + alpha * d.dx;
    s_trial_ = it_.s + alpha * d.ds;
    if (!evaluate_trial(x_trial_)) continue;
    const double th = theta_of(h_trial_, g_trial_, s_trial_);
    const double ph = barrier_value(f_trial_, s_trial_, sl_trial_, su_trial_);
    if (const int kind = acceptable(th, ph, alpha)) {
      finish_step(kind);
      accept(d, alpha, alpha, alpha_d);
      return LineSearchOutcome::kAccepted;
    }
    if (alpha == alpha_max && st_.second_order_correction && th >= theta && theta > 0.0) {
      // Second-order correction (up to 4 times, as Ipopt) against the Maratos effect.
      Eigen::VectorXd c_eq = alpha * h_ + h_trial_;
      Eigen::VectorXd c_ineq = alpha * (g_ + it_.s) + (g_trial_ + s_trial_);
      double theta_soc_old = theta;
      for (int p = 0; p < 4; ++p) {
        solve_for_direction(mu_, nullptr, nullptr, nullptr, c_eq, c_ineq, dir_aux_);
        const double alpha_soc = max_primal_step(dir_aux_, tau_);
        x_trial_ = it_.x + alpha_soc * dir_aux_.dx;
        s_trial_ = it_.s + alpha_soc * dir_aux_.ds;
        if (!evaluate_trial(x_trial_)) break;
        const double th_soc = theta_of(h_trial_, g_trial_, s_trial_);
        const double ph_soc = barrier_value(f_trial_, s_trial_, sl_trial_, su_trial_);
        if (const int kind = acceptable(th_soc, ph_soc, alpha)) {
          finish_step(kind);
          accept(dir_aux_, alpha_soc, alpha_soc, max_dual_step(dir_aux_, tau_));
          return LineSearchOutcome::kAccepted;
        }
        if (th_soc > 0.99 * theta_soc_old) break;
        theta_soc_old = th_soc;
        c_eq = alpha_soc * c_eq + h_trial_;
        c_ineq = alpha_soc * c_ineq + (g_trial_ + s_trial_);
      }
    }
  }
  return LineSearchOutcome::kFailed;
}

}  // namespace formation::solver::internal
