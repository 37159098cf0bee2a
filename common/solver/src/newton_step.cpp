// Steps 2-4 of Algorithm 1: the barrier parameter, the Newton direction from
// the reduced KKT system (kkt_system.h) and the fraction-to-boundary limits.
#include "solve_run.h"

#include <algorithm>

#include "scoped_timer.h"
#include "step_length.h"

namespace formation::solver::internal {

void SolveRun::update_barrier_monotone() {
  // Fiacco–McCormick: solve each barrier problem to κ_ε μ, then shrink μ
  // superlinearly. Several decreases in one iteration are allowed.
  const double mu_min = st_.tolerance / 10.0;
  for (int guard = 0; guard < 50 && mu_ > mu_min; ++guard) {
    if (!force_mu_decrease_ && kkt_error(mu_) > st_.barrier_tolerance_factor * mu_) break;
    force_mu_decrease_ = false;
    mu_ = std::max(mu_min, std::min(st_.mu_decrease_factor * mu_,
                                    std::pow(mu_, st_.mu_superlinear_power)));
  }
  tau_ = std::max(st_.fraction_to_boundary_min, 1.0 - mu_);
}

void SolveRun::solve_for_direction(double mu, const Eigen::VectorXd* corr_s,
                                   const Eigen::VectorXd* corr_l, const Eigen::VectorXd* corr_u,
                                   const Eigen::VectorXd& eq_residual,
                                   const Eigen::VectorXd& ineq_residual, Direction& d) {
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  // Perturbed complementarity residuals S λ − μ e, (X − X_l) z_l − μ e, ...
  rs_ = (it_.s.array() * it_.lambda.array() - mu).matrix();
  rzl_ = (sl_.array() * it_.zl.array() - mu).matrix();
  rzu_ = (su_.array() * it_.zu.array() - mu).matrix();
  if (corr_s) rs_ += *corr_s;
  if (corr_l) rzl_ += *corr_l;
  if (corr_u) rzu_ += *corr_u;

  rhs_.resize(n_ + me_ + mi_);
  auto rx = rhs_.head(n_);
  rx = -rd_;
  for (int k = 0; k < nl_; ++k) rx[li[k]] -= rzl_[k] / sl_[k];
  for (int k = 0; k < nu_; ++k) rx[ui[k]] += rzu_[k] / su_[k];
  rhs_.segment(n_, me_) = -eq_residual;
  rhs_.tail(mi_) = -ineq_residual + (rs_.array() / it_.lambda.array()).matrix();

  {
    ScopedTimer timer(timings_.linear_solve_s);
    kkt_.solve(rhs_, st_.iterative_refinement_steps);
  }
  d.dx = rhs_.head(n_);
  d.dw = rhs_.segment(n_, me_);
  d.dlambda = rhs_.tail(mi_);
  // Eliminated blocks: Λ Δs + S Δλ = −r_s,  Z Δ(x − x_l) + (X − X_l) Δz = −r_z.
  d.ds = (-(rs_.array() + it_.s.array() * d.dlambda.array()) / it_.lambda.array()).matrix();
  d.dzl.resize(nl_);
  d.dzu.resize(nu_);
  for (int k = 0; k < nl_; ++k) d.dzl[k] = -(rzl_[k] + it_.zl[k] * d.dx[li[k]]) / sl_[k];
  for (int k = 0; k < nu_; ++k) d.dzu[k] = (it_.zu[k] * d.dx[ui[k]] - rzu_[k]) / su_[k];
}

bool SolveRun::compute_step(std::string* error) {
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  if (!data_.eval_hessian(it_.x, it_.w, it_.lambda)) {
    *error = "Hessian evaluation failed: " + data_.last_evaluation_error();
    return false;
  }
  // Σ_x = (X − X_l)⁻¹ Z_l + (X_u − X)⁻¹ Z_u and the inequality block −S Λ⁻¹.
  primal_diag_.setZero(n_);
  for (int k = 0; k < nl_; ++k) primal_diag_[li[k]] += it_.zl[k] / sl_[k];
  for (int k = 0; k < nu_; ++k) primal_diag_[ui[k]] += it_.zu[k] / su_[k];
  ineq_diag_ = (-it_.s.array() / it_.lambda.array()).matrix();
  kkt_.assemble(data_, primal_diag_, ineq_diag_, st_.primal_regularization_static,
                st_.dual_regularization);
  KktSystem::FactorOutcome outcome;
  {
    ScopedTimer timer(timings_.factorization_s);
    outcome = kkt_.factorize(st_, last_delta_w_);
  }
  factorizations_ += outcome.attempts;
  if (outcome.delta_w > 0.0) inertia_corrections_ += 1;
  if (!outcome.ok) {
    *error = "the KKT matrix could not be given the right inertia (delta_w > " +
             std::to_string(st_.primal_regularization_max) + ")";
    return false;
  }
  delta_w_ = outcome.delta_w;

  Eigen::VectorXd ineq_residual = g_ + it_.s;
  if (!mehrotra_ || complementarity_pairs() == 0) {
    solve_for_direction(mu_, nullptr, nullptr, nullptr, h_, ineq_residual, dir_);
    return true;
  }

  // Mehrotra predictor–corrector: affine-scaling direction (μ = 0), then
  // σ = (μ_aff / μ)^3 and a corrector with the second-order term ΔS_aff Δλ_aff.
  solve_for_direction(0.0, nullptr, nullptr, nullptr, h_, ineq_residual, dir_aux_);
  const double ap = max_primal_step(dir_aux_, 1.0);
  const double ad = max_dual_step(dir_aux_, 1.0);
  double compl_aff = (it_.s + ap * dir_aux_.ds).dot(it_.lambda + ad * dir_aux_.dlambda);
  for (int k = 0; k < nl_; ++k)
    compl_aff += (sl_[k] + ap * dir_aux_.dx[li[k]]) * (it_.zl[k] + ad * dir_aux_.dzl[k]);
  for (int k = 0; k < nu_; ++k)
    compl_aff += (su_[k] - ap * dir_aux_.dx[ui[k]]) * (it_.zu[k] + ad * dir_aux_.dzu[k]);
  const double mu_current = complementarity_average();
  const double mu_aff = std::max(0.0, compl_aff / complementarity_pairs());
  const double sigma = std::clamp(std::pow(mu_aff / mu_current, 3.0), 0.0, 1.0);
  mu_ = std::max(sigma * mu_current, st_.tolerance / 10.0);
  tau_ = std::max(st_.fraction_to_boundary_min, 1.0 - mu_);

  Eigen::VectorXd corr_s = (dir_aux_.ds.array() * dir_aux_.dlambda.array()).matrix();
  Eigen::VectorXd corr_l(nl_), corr_u(nu_);
  for (int k = 0; k < nl_; ++k) corr_l[k] = dir_aux_.dx[li[k]] * dir_aux_.dzl[k];
  for (int k = 0; k < nu_; ++k) corr_u[k] = -dir_aux_.dx[ui[k]] * dir_aux_.dzu[k];
  solve_for_direction(mu_, &corr_s, &corr_l, &corr_u, h_, ineq_residual, dir_);
  return true;
}

double SolveRun::max_primal_step(const Direction& d, double tau) const {
  return std::min(fraction_to_boundary(it_.s, d.ds, tau),
                  fraction_to_bounds(sl_, su_, d.dx, data_.lower_index(), data_.upper_index(), tau));
}

double SolveRun::max_dual_step(const Direction& d, double tau) const {
  return std::min({fraction_to_boundary(it_.lambda, d.dlambda, tau),
                   fraction_to_boundary(it_.zl, d.dzl, tau), fraction_to_boundary(it_.zu, d.dzu, tau)});
}

}  // namespace formation::solver::internal
