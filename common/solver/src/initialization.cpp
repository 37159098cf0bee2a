// Step 0 of Algorithm 1: the initial point, cold or warm, with (λ, s) > 0.
#include "solve_run.h"

#include <algorithm>

#include "step_length.h"

namespace formation::solver::internal {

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

bool SolveRun::warm_start_sizes_match(const PrimalDualPoint& warm, std::string* error) const {
  auto bad = [&](const Eigen::VectorXd& v, Eigen::Index expected, const char* name) {
    if (v.size() == expected) return false;
    *error = std::string("warm start ") + name + " has size " + std::to_string(v.size()) + ", expected " +
             std::to_string(expected);
    return true;
  };
  return !(bad(warm.x, n_, "x") || bad(warm.eq_multipliers, me_, "eq_multipliers") ||
           bad(warm.ineq_multipliers, mi_, "ineq_multipliers") || bad(warm.slacks, mi_, "slacks") ||
           bad(warm.lower_bound_multipliers, n_, "lower_bound_multipliers") ||
           bad(warm.upper_bound_multipliers, n_, "upper_bound_multipliers"));
}

bool SolveRun::initial_primal(const PrimalDualPoint* warm, double push, std::string* error) {
  it_.x.setZero(n_);
  if (warm != nullptr) it_.x = warm->x;
  else data_.problem().initial_point(it_.x);
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(it_.x[i])) {
      *error = "initial point x[" + std::to_string(i) + "] is NaN or inf";
      return false;
    }
  }
  push_into_bounds(it_.x, push);
  return true;
}

bool SolveRun::initial_duals_warm(const PrimalDualPoint& warm, double push, std::string* error) {
  const auto& li = data_.lower_index();
  const auto& ui = data_.upper_index();
  it_.w = warm.eq_multipliers;
  // Slacks from the constraints at the warm x, as Ipopt does, not the
  // warm point's own: after a receding-horizon shift the slacks of the new
  // last stage (and any row whose data moved) no longer match g(x), and a
  // mismatch of that size blocks the first steps at the fraction-to-boundary
  // rule. Only rows g_i(x) >= 0 start infeasible (s = push).
  for (int i = 0; i < mi_; ++i) {
    it_.s[i] = std::max(-g_[i], push);
    it_.lambda[i] = std::max(warm.ineq_multipliers[i], push);
  }
  for (int k = 0; k < nl_; ++k) it_.zl[k] = std::max(warm.lower_bound_multipliers[li[k]], push);
  for (int k = 0; k < nu_; ++k) it_.zu[k] = std::max(warm.upper_bound_multipliers[ui[k]], push);
  if (!it_.w.allFinite() || !it_.lambda.allFinite() || !it_.s.allFinite() || !it_.zl.allFinite() ||
      !it_.zu.allFinite()) {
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
  return true;
}

void SolveRun::initial_duals_cold() {
  it_.w.setZero(me_);
  for (int i = 0; i < mi_; ++i) it_.s[i] = std::max(-g_[i], st_.bound_push);
  it_.lambda.setOnes(mi_);
  it_.zl.setOnes(nl_);
  it_.zu.setOnes(nu_);
  mu_ = st_.mu_initial;
  if (st_.cold_multipliers != ColdMultipliers::kCentralPath) return;
  // On the central path, s λ = μ₀, capped at 1: a row far from binding
  // starts with a multiplier near 0 instead of 1. With λ = 1 on every row
  // the constraints' curvature (the concave distance rows of thousands of
  // pairs) entered the Hessian of the Lagrangian at full weight, the first
  // steps needed δ_w ~ 1, μ fell before the iterate had moved, and a 24-UAV
  // joint problem crept along in steps of 1e-3 to the iteration cap
  // (docs/solver.md, "Starting point").
  for (int i = 0; i < mi_; ++i) it_.lambda[i] = std::min(1.0, mu_ / it_.s[i]);
  for (int k = 0; k < nl_; ++k) it_.zl[k] = std::min(1.0, mu_ / sl_[k]);
  for (int k = 0; k < nu_; ++k) it_.zu[k] = std::min(1.0, mu_ / su_[k]);
}

StartStatus SolveRun::initialize(const PrimalDualPoint* warm, std::string* error) {
  n_ = data_.n();
  me_ = data_.m_eq();
  mi_ = data_.m_ineq();
  nl_ = static_cast<int>(data_.lower_index().size());
  nu_ = static_cast<int>(data_.upper_index().size());
  if (warm != nullptr && !warm_start_sizes_match(*warm, error)) return StartStatus::kInvalid;
  const double push = warm ? st_.warm_start_push : st_.bound_push;
  if (!initial_primal(warm, push, error)) return StartStatus::kInvalid;
  if (!data_.eval_functions(it_.x, f_, h_, g_) || !data_.eval_first_derivatives(it_.x)) {
    *error = "at the initial point: " + data_.last_evaluation_error();
    return StartStatus::kEvaluationFailed;
  }
  bound_slacks(it_.x, data_.lower(), data_.upper(), data_.lower_index(), data_.upper_index(), sl_, su_);
  it_.s.resize(mi_);
  it_.lambda.resize(mi_);
  it_.zl.resize(nl_);
  it_.zu.resize(nu_);
  if (warm != nullptr) {
    if (!initial_duals_warm(*warm, push, error)) return StartStatus::kInvalid;
  } else {
    initial_duals_cold();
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
  return StartStatus::kReady;
}

}  // namespace formation::solver::internal
