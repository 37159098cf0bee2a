// Algorithm 1 of the seed paper (§4.2), step by step:
//   Step 0  initial point with (λ, s) > 0          -> initialize()
//   Step 1  convergence test                        -> check_termination()
//   Step 2  choose μ_k                              -> update_barrier_monotone() / Mehrotra in compute_step()
//   Step 3  solve F'_μ(v) Δv = −F_μ(v)              -> compute_step() on the reduced KKT system
//   Step 4  α̂_s, α̂_λ (distance to the boundary)     -> step_length.h
//   Step 5  backtracking on a merit function        -> line_search_l1() / line_search_paper()
//   Step 6  v ← v + Λ Δv                            -> accept()
// docs/solver.md gives the equations and where they depart from the paper.

#include "formation/solver/interior_point_solver.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <string>

#include "iterate.h"
#include "kkt_system.h"
#include "problem_data.h"
#include "scoped_timer.h"
#include "step_length.h"

namespace formation::solver {

struct InteriorPointSolver::Workspace {
  KktSystem kkt;
};

namespace {

constexpr double kMultiplierSafeguard = 1e10;  // κ_Σ: keeps z_i s_i within [μ/κ_Σ, κ_Σ μ]
constexpr double kScaleMax = 100.0;            // s_max of the scaled KKT error
constexpr double kPenaltyRho = 0.1;            // ρ of the ℓ1 penalty update
constexpr int kInfeasibleStreak = 5;
constexpr int kMaxConsecutiveLineSearchFailures = 5;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// θ = ‖h‖₁ + ‖g + s‖₁: the constraint violation the filter and the ℓ1
// merit measure (at the iterate or at a trial point).
double theta_of(const Eigen::VectorXd& h, const Eigen::VectorXd& g, const Eigen::VectorXd& s) {
  return h.lpNorm<1>() + (g + s).lpNorm<1>();
}

double log_sum(const Eigen::VectorXd& v) { return v.array().log().sum(); }

class SolveRun {
 public:
  SolveRun(const SolverSettings& settings, ProblemData& data, KktSystem& kkt)
      : st_(settings), data_(data), kkt_(kkt) {}

  SolverResult run(const PrimalDualPoint* warm_start, bool reused_symbolic, double symbolic_s);

 private:
  using Clock = std::chrono::steady_clock;

  bool initialize(const PrimalDualPoint* warm_start, std::string* error);
  void push_into_bounds(Eigen::VectorXd& x, double push) const;
  void compute_dual_residual();
  double kkt_error(double mu) const;
  double complementarity_average() const;
  int complementarity_pairs() const { return mi_ + nl_ + nu_; }
  void update_barrier_monotone();
  bool compute_step(std::string* error);
  void solve_for_direction(double mu, const Eigen::VectorXd* corr_s, const Eigen::VectorXd* corr_l,
                           const Eigen::VectorXd* corr_u, const Eigen::VectorXd& eq_residual,
                           const Eigen::VectorXd& ineq_residual, Direction& out);
  // Fraction-to-boundary step limits (Step 4): primal over s and the bound
  // slacks, dual over λ, z_l, z_u.
  double max_primal_step(const Direction& d, double tau) const;
  double max_dual_step(const Direction& d, double tau) const;
  enum class LineSearchOutcome { kAccepted, kFailed };
  LineSearchOutcome line_search_l1();
  LineSearchOutcome line_search_filter();
  bool tiny_step(const Direction& d, double alpha_max, double alpha_d);
  double barrier_directional_derivative(const Direction& d) const;
  LineSearchOutcome line_search_paper();
  bool try_fallback_step();
  double barrier_value(double f, const Eigen::VectorXd& s, const Eigen::VectorXd& sl,
                       const Eigen::VectorXd& su) const;
  double residual_norm_squared(const Iterate& v, const Eigen::VectorXd& h,
                               const Eigen::VectorXd& g);
  bool evaluate_trial(const Eigen::VectorXd& x);
  void accept(const Direction& d, double alpha_p, double alpha_s, double alpha_d);
  bool infeasibility_stationary() const;
  double constraint_violation() const;  // max(‖h‖∞, ‖max(g, 0)‖∞)
  void fill_result(SolverResult& result) const;

  const SolverSettings& st_;
  ProblemData& data_;
  KktSystem& kkt_;
  int n_ = 0, me_ = 0, mi_ = 0, nl_ = 0, nu_ = 0;

  Iterate it_;
  double f_ = 0.0;
  Eigen::VectorXd h_, g_, sl_, su_, rd_;
  // Trial point of the line search.
  Eigen::VectorXd x_trial_, s_trial_, h_trial_, g_trial_, sl_trial_, su_trial_;
  double f_trial_ = 0.0;

  Direction dir_, dir_aux_;
  Eigen::VectorXd rhs_, rs_, rzl_, rzu_, work_n_, primal_diag_, ineq_diag_;
  // Filter of (θ, φ) pairs (Wächter & Biegler 2006), reset when μ changes.
  std::vector<std::pair<double, double>> filter_;
  double filter_mu_ = -1.0, theta_max_ = -1.0, theta_min_ = 0.0;
  double mu_ = 0.1, tau_ = 0.99, penalty_ = 0.0, delta_w_ = 0.0, last_delta_w_ = 0.0;
  bool mehrotra_ = false;
  bool feasible_mode_ = false;  // see SolverSettings::stay_feasible
  bool initialized_ = false;    // the iterate and its function values exist
  bool force_mu_decrease_ = false;
  int iterations_ = 0, factorizations_ = 0, inertia_corrections_ = 0;
  int acceptable_streak_ = 0, infeasible_streak_ = 0, line_search_failures_ = 0;
  double streak_violation_ = 0.0;
  double last_alpha_p_ = 0.0, last_alpha_d_ = 0.0, last_alpha_max_ = 0.0;
  SolverTimings timings_;
};

// ---------------------------------------------------------------- Step 0 --

void SolveRun::push_into_bounds(Eigen::VectorXd& x, double push) const {
  const Eigen::VectorXd& l = data_.lower();
  const Eigen::VectorXd& u = data_.upper();
  for (int i = 0; i < n_; ++i) {
    const bool has_l = std::isfinite(l[i]), has_u = std::isfinite(u[i]);
    if (has_l && has_u) {
      const double width = u[i] - l[i];
      const double pl = std::min(push * std::max(1.0, std::abs(l[i])), push * width);
      const double pu = std::min(push * std::max(1.0, std::abs(u[i])), push * width);
      x[i] = std::clamp(x[i], l[i] + pl, u[i] - pu);
    } else if (has_l) {
      x[i] = std::max(x[i], l[i] + push * std::max(1.0, std::abs(l[i])));
    } else if (has_u) {
      x[i] = std::min(x[i], u[i] - push * std::max(1.0, std::abs(u[i])));
    }
  }
}

bool SolveRun::initialize(const PrimalDualPoint* warm, std::string* error) {
  n_ = data_.n();
  me_ = data_.m_eq();
  mi_ = data_.m_ineq();
  nl_ = static_cast<int>(data_.lower_index().size());
  nu_ = static_cast<int>(data_.upper_index().size());
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();

  it_.x.setZero(n_);
  if (warm != nullptr) {
    auto bad = [&](const Eigen::VectorXd& v, Eigen::Index expected, const char* name) {
      if (v.size() == expected) return false;
      *error = std::string("warm start ") + name + " has size " + std::to_string(v.size()) +
               ", expected " + std::to_string(expected);
      return true;
    };
    if (bad(warm->x, n_, "x") || bad(warm->eq_multipliers, me_, "eq_multipliers") ||
        bad(warm->ineq_multipliers, mi_, "ineq_multipliers") ||
        bad(warm->slacks, mi_, "slacks") ||
        bad(warm->lower_bound_multipliers, n_, "lower_bound_multipliers") ||
        bad(warm->upper_bound_multipliers, n_, "upper_bound_multipliers")) {
      return false;
    }
    it_.x = warm->x;
  } else {
    data_.problem().initial_point(it_.x);
  }
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(it_.x[i])) {
      *error = "initial point x[" + std::to_string(i) + "] is NaN or inf";
      return false;
    }
  }
  const double push = warm ? st_.warm_start_push : st_.bound_push;
  push_into_bounds(it_.x, push);

  if (!data_.eval_functions(it_.x, f_, h_, g_) || !data_.eval_first_derivatives(it_.x)) {
    *error = "at the initial point: " + data_.last_evaluation_error();
    return false;
  }
  bound_slacks(it_.x, data_.lower(), data_.upper(), li, ui, sl_, su_);

  it_.s.resize(mi_);
  it_.lambda.resize(mi_);
  it_.zl.resize(nl_);
  it_.zu.resize(nu_);
  if (warm != nullptr) {
    it_.w = warm->eq_multipliers;
    // Slacks from the constraints at the warm x, as Ipopt does, not the
    // warm point's own: after a receding-horizon shift the slacks of the new
    // last stage (and any row whose data moved) no longer match g(x), and a
    // mismatch of that size blocks the first steps at the fraction-to-boundary
    // rule. Only rows g_i(x) >= 0 start infeasible (s = push).
    for (int i = 0; i < mi_; ++i) {
      it_.s[i] = std::max(-g_[i], push);
      it_.lambda[i] = std::max(warm->ineq_multipliers[i], push);
    }
    for (int k = 0; k < nl_; ++k) it_.zl[k] = std::max(warm->lower_bound_multipliers[li[k]], push);
    for (int k = 0; k < nu_; ++k) it_.zu[k] = std::max(warm->upper_bound_multipliers[ui[k]], push);
    if (!it_.w.allFinite() || !it_.lambda.allFinite() || !it_.s.allFinite() ||
        !it_.zl.allFinite() || !it_.zu.allFinite()) {
      *error = "warm start has NaN or inf multipliers or slacks";
      return false;
    }
    // Start the barrier where the warm point is: its average complementarity.
    // Then no inequality pair starts below it (s_i λ_i >= μ, by raising s_i):
    // an active row of the previous solve has s_i ≈ 0 with a large λ_i, and
    // such a pair far off the central path holds the first steps at the
    // fraction-to-boundary rule (the warm MPC benchmarks: docs/solver.md).
    mu_ = std::max(complementarity_average(), st_.tolerance / 10.0);
    for (int i = 0; i < mi_; ++i)
      if (it_.s[i] * it_.lambda[i] < mu_) it_.s[i] = mu_ / it_.lambda[i];
  } else {
    it_.w.setZero(me_);
    for (int i = 0; i < mi_; ++i) it_.s[i] = std::max(-g_[i], st_.bound_push);
    it_.lambda.setOnes(mi_);
    it_.zl.setOnes(nl_);
    it_.zu.setOnes(nu_);
    mu_ = st_.mu_initial;
  }
  tau_ = std::max(st_.fraction_to_boundary_min, 1.0 - mu_);
  mehrotra_ = st_.barrier == BarrierStrategy::kMehrotra;
  if (st_.stay_feasible && st_.merit != MeritFunction::kResidualNormSquared && mi_ > 0 &&
      (g_.array() < 0.0).all()) {
    feasible_mode_ = true;
    it_.s = -g_;
  }
  compute_dual_residual();
  initialized_ = true;
  return true;
}

// ---------------------------------------------------------------- Step 1 --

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

// ---------------------------------------------------------------- Step 2 --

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

// ---------------------------------------------------------------- Step 3 --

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

// ---------------------------------------------------------------- Step 4 --

double SolveRun::max_primal_step(const Direction& d, double tau) const {
  return std::min(fraction_to_boundary(it_.s, d.ds, tau),
                  fraction_to_bounds(sl_, su_, d.dx, data_.lower_index(), data_.upper_index(), tau));
}

double SolveRun::max_dual_step(const Direction& d, double tau) const {
  return std::min({fraction_to_boundary(it_.lambda, d.dlambda, tau),
                   fraction_to_boundary(it_.zl, d.dzl, tau), fraction_to_boundary(it_.zu, d.dzu, tau)});
}

// ---------------------------------------------------------------- Step 5 --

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

// ---------------------------------------------------------------- Step 6 --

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

// ------------------------------------------------------------ main loop --

SolverResult SolveRun::run(const PrimalDualPoint* warm_start, bool reused_symbolic,
                           double symbolic_s) {
  const auto start = Clock::now();
  SolverResult result;
  result.reused_symbolic = reused_symbolic;
  timings_.symbolic_s = symbolic_s;
  auto finish = [&](SolverStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    fill_result(result);
    result.timings = timings_;
    result.timings.evaluation_s = data_.evaluation_seconds();
    result.timings.total_s =
        std::chrono::duration<double>(Clock::now() - start).count() + symbolic_s;
    return result;
  };

  std::string error;
  if (!initialize(warm_start, &error)) {
    const bool invalid = error.rfind("warm start", 0) == 0 || error.rfind("initial point x", 0) == 0;
    return finish(invalid ? SolverStatus::kInvalidProblem : SolverStatus::kEvaluationError, error);
  }

  for (;;) {
    // Step 1: convergence test on the unperturbed (μ = 0) KKT conditions.
    const double error0 = kkt_error(0.0);
    if (error0 <= st_.tolerance) return finish(SolverStatus::kSolved, "converged");
    acceptable_streak_ = error0 <= st_.acceptable_tolerance ? acceptable_streak_ + 1 : 0;
    if (acceptable_streak_ >= st_.acceptable_iterations)
      return finish(SolverStatus::kAcceptable, "converged to the acceptable tolerance");
    if (it_.x.lpNorm<Eigen::Infinity>() > st_.diverging_iterate_norm || f_ < -1e20)
      return finish(SolverStatus::kDiverging, "iterates diverge: the problem may be unbounded");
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
        return finish(SolverStatus::kLocallyInfeasible,
                      "converged to a point of minimal constraint violation");
      infeasible_streak_ = 0;
    }
    if (iterations_ >= st_.max_iterations)
      return finish(SolverStatus::kMaxIterations,
                    "reached max_iterations = " + std::to_string(st_.max_iterations));
    if (st_.max_wall_time_s > 0.0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > st_.max_wall_time_s)
      return finish(SolverStatus::kTimeLimit, "reached the wall-time limit");

    if (st_.print_level > 0) {
      std::fprintf(stderr,
                   "it %4d  f %+.8e  err %.2e  inf_pr %.2e  inf_du %.2e  mu %.1e  nu %.1e  dw %.1e  "
                   "a_p %.1e (max %.1e)  a_d %.1e%s\n",
                   iterations_, f_, error0, std::max(h_.size() ? h_.lpNorm<Eigen::Infinity>() : 0.0,
                                                     g_.size() ? (g_ + it_.s).lpNorm<Eigen::Infinity>() : 0.0),
                   rd_.lpNorm<Eigen::Infinity>(), mu_, penalty_, delta_w_, last_alpha_p_,
                   last_alpha_max_, last_alpha_d_, feasible_mode_ ? "  feasible" : "");
    }
    // Step 2: barrier parameter.
    if (!mehrotra_) update_barrier_monotone();

    // Step 3: Newton direction from the reduced KKT system.
    if (!compute_step(&error)) return finish(SolverStatus::kNumericalError, error);

    // Steps 4–6: step lengths, line search, update.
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
        return finish(SolverStatus::kLocallyInfeasible,
                      "line search failed at a point of minimal constraint violation");
      if (line_search_failures_ >= kMaxConsecutiveLineSearchFailures)
        return finish(SolverStatus::kNumericalError,
                      "the line search failed " + std::to_string(line_search_failures_) +
                          " times in a row");
      force_mu_decrease_ = true;
      iterations_ += 1;
      continue;
    }
    line_search_failures_ = 0;
    iterations_ += 1;
    if (!data_.eval_first_derivatives(it_.x))
      return finish(SolverStatus::kEvaluationError,
                    "derivatives at an accepted point: " + data_.last_evaluation_error());
    compute_dual_residual();
  }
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

}  // namespace

InteriorPointSolver::InteriorPointSolver(SolverSettings settings)
    : settings_(settings), workspace_(std::make_unique<Workspace>()) {}
InteriorPointSolver::~InteriorPointSolver() = default;
InteriorPointSolver::InteriorPointSolver(InteriorPointSolver&&) noexcept = default;
InteriorPointSolver& InteriorPointSolver::operator=(InteriorPointSolver&&) noexcept = default;

SolverResult InteriorPointSolver::solve(NlpProblem& problem, const PrimalDualPoint* warm_start) {
  SolverResult invalid;
  invalid.status = SolverStatus::kInvalidProblem;
  std::string error;
  if (!settings_.validate(&error)) {
    invalid.message = error;
    return invalid;
  }
  ProblemData data(problem);
  if (!data.setup(&error)) {
    invalid.message = error;
    return invalid;
  }
  double symbolic_s = 0.0;
  const bool reuse = workspace_->kkt.matches(data);
  if (!reuse) {
    ScopedTimer timer(symbolic_s);
    if (!workspace_->kkt.setup(data, &error)) {
      invalid.status = SolverStatus::kNumericalError;
      invalid.message = error;
      return invalid;
    }
  }
  SolveRun run(settings_, data, workspace_->kkt);
  return run.run(warm_start, reuse, symbolic_s);
}

}  // namespace formation::solver
