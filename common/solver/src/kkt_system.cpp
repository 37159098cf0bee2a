#include "kkt_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace formation::solver {

bool KktSystem::setup(const ProblemData& data, std::string* error) {
  ready_ = false;
  n_ = data.n();
  m_eq_ = data.m_eq();
  m_ineq_ = data.m_ineq();
  dim_ = n_ + m_eq_ + m_ineq_;
  hess_pattern_ = data.hess_pattern();
  jac_eq_pattern_ = data.jac_eq_pattern();
  jac_ineq_pattern_ = data.jac_ineq_pattern();

  // Every slot of the full symmetric matrix, as (col, row); duplicates merge.
  std::vector<int> slot_row, slot_col;
  auto add = [&](int r, int c) {
    slot_row.push_back(r);
    slot_col.push_back(c);
    return static_cast<int>(slot_row.size()) - 1;
  };
  std::vector<int> hl, hu, el, eu, il, iu, dg;
  for (int k = 0; k < hess_pattern_.nonzeros(); ++k) {
    const int r = hess_pattern_.rows[k], c = hess_pattern_.cols[k];
    hl.push_back(add(r, c));
    hu.push_back(r == c ? -1 : add(c, r));
  }
  for (int k = 0; k < jac_eq_pattern_.nonzeros(); ++k) {
    const int r = n_ + jac_eq_pattern_.rows[k], c = jac_eq_pattern_.cols[k];
    el.push_back(add(r, c));
    eu.push_back(add(c, r));
  }
  for (int k = 0; k < jac_ineq_pattern_.nonzeros(); ++k) {
    const int r = n_ + m_eq_ + jac_ineq_pattern_.rows[k], c = jac_ineq_pattern_.cols[k];
    il.push_back(add(r, c));
    iu.push_back(add(c, r));
  }
  for (int i = 0; i < dim_; ++i) dg.push_back(add(i, i));

  // Slots in (col, row) order by two stable counting passes, by row then by
  // column: linear in the slots, where a comparison sort was the largest
  // part of a new pattern's setup.
  std::vector<int> by_row(slot_row.size()), order(slot_row.size()), count(static_cast<size_t>(dim_) + 1);
  auto counting_pass = [&](const std::vector<int>& key, const std::vector<int>& in, std::vector<int>& out) {
    std::fill(count.begin(), count.end(), 0);
    for (int slot : in) count[static_cast<size_t>(key[slot]) + 1] += 1;
    for (int i = 0; i < dim_; ++i) count[static_cast<size_t>(i) + 1] += count[static_cast<size_t>(i)];
    for (int slot : in) out[static_cast<size_t>(count[static_cast<size_t>(key[slot])]++)] = slot;
  };
  std::iota(order.begin(), order.end(), 0);
  counting_pass(slot_row, order, by_row);
  counting_pass(slot_col, by_row, order);
  std::vector<int> position(slot_row.size(), -1);
  col_starts_.assign(static_cast<size_t>(dim_) + 1, 0);
  row_indices_.clear();
  int prev_r = -1, prev_c = -1;
  for (int slot : order) {
    const int r = slot_row[slot], c = slot_col[slot];
    if (r != prev_r || c != prev_c) {
      row_indices_.push_back(r);
      col_starts_[static_cast<size_t>(c) + 1] += 1;
      prev_r = r;
      prev_c = c;
    }
    position[slot] = static_cast<int>(row_indices_.size()) - 1;
  }
  for (int c = 0; c < dim_; ++c) col_starts_[c + 1] += col_starts_[c];

  auto map = [&](const std::vector<int>& slots) {
    std::vector<int> out(slots.size());
    for (size_t k = 0; k < slots.size(); ++k) out[k] = slots[k] < 0 ? -1 : position[slots[k]];
    return out;
  };
  hess_lo_ = map(hl);
  hess_up_ = map(hu);
  jac_eq_lo_ = map(el);
  jac_eq_up_ = map(eu);
  jac_ineq_lo_ = map(il);
  jac_ineq_up_ = map(iu);
  diag_ = map(dg);
  base_values_.assign(row_indices_.size(), 0.0);
  values_.assign(row_indices_.size(), 0.0);
  removed_regularization_.setZero(dim_);
  residual_.setZero(dim_);
  correction_.setZero(dim_);
  solution_.setZero(dim_);
  if (!ldl_.analyze(dim_, col_starts_, row_indices_, error)) return false;
  ready_ = true;
  return true;
}

bool KktSystem::matches(const ProblemData& data) const {
  return ready_ && n_ == data.n() && m_eq_ == data.m_eq() && m_ineq_ == data.m_ineq() &&
         hess_pattern_ == data.hess_pattern() && jac_eq_pattern_ == data.jac_eq_pattern() &&
         jac_ineq_pattern_ == data.jac_ineq_pattern();
}

void KktSystem::assemble(const ProblemData& data, const Eigen::VectorXd& primal_diagonal,
                         const Eigen::VectorXd& ineq_diagonal, double primal_regularization,
                         double dual_regularization) {
  std::fill(base_values_.begin(), base_values_.end(), 0.0);
  const Eigen::VectorXd& hv = data.hess_values();
  for (size_t k = 0; k < hess_lo_.size(); ++k) {
    base_values_[hess_lo_[k]] += hv[static_cast<Eigen::Index>(k)];
    if (hess_up_[k] >= 0) base_values_[hess_up_[k]] += hv[static_cast<Eigen::Index>(k)];
  }
  const Eigen::VectorXd& ev = data.jac_eq_values();
  for (size_t k = 0; k < jac_eq_lo_.size(); ++k) {
    base_values_[jac_eq_lo_[k]] += ev[static_cast<Eigen::Index>(k)];
    base_values_[jac_eq_up_[k]] += ev[static_cast<Eigen::Index>(k)];
  }
  const Eigen::VectorXd& iv = data.jac_ineq_values();
  for (size_t k = 0; k < jac_ineq_lo_.size(); ++k) {
    base_values_[jac_ineq_lo_[k]] += iv[static_cast<Eigen::Index>(k)];
    base_values_[jac_ineq_up_[k]] += iv[static_cast<Eigen::Index>(k)];
  }
  for (int i = 0; i < n_; ++i) {
    // ε_w stays in the step, like δ_w: a tiny proximal term. Refining it
    // away would chase a singular matrix when the primal block is (nearly)
    // zero, as on unbounded or linear problems.
    base_values_[diag_[i]] += primal_diagonal[i] + primal_regularization;
    removed_regularization_[i] = 0.0;
  }
  for (int i = 0; i < m_eq_; ++i) {
    base_values_[diag_[n_ + i]] -= dual_regularization;
    removed_regularization_[n_ + i] = -dual_regularization;
  }
  for (int i = 0; i < m_ineq_; ++i) {
    base_values_[diag_[n_ + m_eq_ + i]] += ineq_diagonal[i] - dual_regularization;
    removed_regularization_[n_ + m_eq_ + i] = -dual_regularization;
  }
}

KktSystem::FactorOutcome KktSystem::factorize(const SolverSettings& settings,
                                              double& last_delta_w) {
  // Ipopt's inertia-correction constants (Wächter & Biegler 2006, Alg. IC).
  constexpr double kDeltaMin = 1e-20, kDecrease = 1.0 / 3.0, kIncrease = 8.0,
                   kFirstIncrease = 100.0;
  FactorOutcome outcome;
  // δ_w = 0 factorizes the assembled values themselves; a correction
  // copies them once and then changes only the primal diagonal per attempt.
  bool copied = false;
  auto try_delta = [&](double delta) {
    if (delta == 0.0) {
      corrected_ = false;
    } else {
      if (!copied) values_ = base_values_, copied = true;
      for (int i = 0; i < n_; ++i) values_[diag_[i]] = base_values_[diag_[i]] + delta;
      corrected_ = true;
    }
    Inertia inertia;
    const bool nonsingular = ldl_.factorize(factorized(), &inertia);
    outcome.attempts += 1;
    return nonsingular && inertia.positive == n_ && inertia.negative == m_eq_ + m_ineq_;
  };

  if (try_delta(0.0)) {
    outcome.ok = true;
    return outcome;
  }
  double delta = last_delta_w == 0.0
                     ? settings.primal_regularization_first
                     : std::max(kDeltaMin, kDecrease * last_delta_w);
  const bool first_time = last_delta_w == 0.0;
  while (delta <= settings.primal_regularization_max) {
    if (try_delta(delta)) {
      last_delta_w = delta;
      outcome.ok = true;
      outcome.delta_w = delta;
      return outcome;
    }
    delta *= first_time ? kFirstIncrease : kIncrease;
  }
  return outcome;
}

void KktSystem::multiply_unregularized(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  // The lower triangle alone (rows from the diagonal down, each column's rows
  // ascending): entry (r, c) adds A_rc v_c to out[r] and, below the diagonal,
  // A_rc v_r to out[c]. out[i] then sums A_ic v_c over c in ascending order,
  // as a pass over both triangles would: the same sum, bit for bit, from half
  // the entries read.
  const std::vector<double>& values = factorized();
  out.setZero(dim_);
  for (int c = 0; c < dim_; ++c) {
    const double vc = v[c];
    const int diagonal = diag_[static_cast<size_t>(c)];
    double oc = out[c] + values[static_cast<size_t>(diagonal)] * vc;
    for (int p = diagonal + 1; p < col_starts_[c + 1]; ++p) {
      const int r = row_indices_[p];
      out[r] += values[p] * vc;
      oc += values[p] * v[r];
    }
    out[c] = oc;
  }
  out -= removed_regularization_.cwiseProduct(v);
}

void KktSystem::solve(Eigen::VectorXd& rhs, int refinement_steps) {
  solution_ = rhs;
  ldl_.solve(solution_);
  const double rhs_norm = rhs.lpNorm<Eigen::Infinity>();
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0; step < refinement_steps; ++step) {
    multiply_unregularized(solution_, residual_);
    residual_ = rhs - residual_;
    const double norm = residual_.lpNorm<Eigen::Infinity>();
    if (norm >= previous) {
      // The last correction made things worse (a singular Jacobian makes the
      // unregularized system inconsistent): undo it and stop.
      solution_ -= correction_;
      break;
    }
    if (!(norm > 1e-14 * (1.0 + rhs_norm))) break;
    previous = norm;
    correction_ = residual_;
    ldl_.solve(correction_);
    solution_ += correction_;
  }
  rhs = solution_;
}

}  // namespace formation::solver
