#include "formation/model/formation_problem.h"

#include <cmath>
#include <map>
#include <tuple>

#include "formation/model/threat_geometry.h"
#include "formation_terms.h"

namespace formation::model {

const char* to_string(RowKind kind) {
  switch (kind) {
    case RowKind::kSpeedIncrease: return "speed_increase";
    case RowKind::kSpeedDecrease: return "speed_decrease";
    case RowKind::kTerrain: return "terrain";
    case RowKind::kKeepOut: return "keep_out";
    case RowKind::kHalfSpace: return "half_space";
    case RowKind::kBall: return "ball";
    case RowKind::kLateral: return "lateral";
    case RowKind::kPairCollision: return "pair_collision";
    case RowKind::kPairLink: return "pair_link";
    case RowKind::kAwayCone: return "away_cone";
  }
  return "?";
}

using namespace detail;

FormationProblem::FormationProblem(FormationProblemData data) : data_(std::move(data)) {
  n_ = num_vehicles();
  for (const InequalityRow& row : data_.rows) has_fallback_slack_ = has_fallback_slack_ || gives_on_fallback_slack(row);
  footprints_.reserve(data_.mountains.size());
  for (const Threat& mountain : data_.mountains) footprints_.emplace_back(mountain, data_.terrain_buffer);
  build_patterns();
}

solver::ProblemDimensions FormationProblem::dimensions() const {
  return {data_.horizon * n_ * (kVarsPerStage + (has_fallback_slack_ ? 1 : 0)), data_.horizon * n_ * kEqPerStage,
          static_cast<int>(data_.rows.size())};
}

int FormationProblem::slack_of(const InequalityRow& row) const {
  if (!is_elastic(row)) return -1;
  return gives_on_fallback_slack(row) ? fallback_slack(row.stage, row.vehicle) : var(row.stage, row.vehicle) + kE;
}

Eigen::VectorXd FormationProblem::without_slack(Eigen::VectorXd x) const {
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      x[var(k, i) + kE] = 0;
      if (has_fallback_slack_) x[fallback_slack(k, i)] = 0;
    }
  return x;
}

Eigen::Vector3d FormationProblem::position(const Eigen::VectorXd& x, int stage, int vehicle) const {
  return x.segment<3>(var(stage, vehicle) + kPx);
}
Eigen::Vector3d FormationProblem::control(const Eigen::VectorXd& x, int stage, int vehicle) const {
  return x.segment<3>(var(stage, vehicle) + kV);
}

Eigen::VectorXd FormationProblem::rollout(const std::vector<double>& speeds) const {
  Eigen::VectorXd x(dimensions().num_variables);
  for (int i = 0; i < n_; ++i) {
    Eigen::Vector4d s = data_.vehicles[i].state0;
    const double v = speeds[i];
    for (int k = 0; k < data_.horizon; ++k) {
      s += data_.dt * Eigen::Vector4d(v * std::cos(s[3]), v * std::sin(s[3]), 0, 0);
      const int o = var(k, i);
      x.segment<3>(o) << v, 0, 0;
      x.segment<4>(o + kPx) = s;
      x[o + kE] = 0;
      if (has_fallback_slack_) x[fallback_slack(k, i)] = 0;
    }
  }
  fit_elastic(x);
  return x;
}

void FormationProblem::fit_elastic(Eigen::VectorXd& x, double margin) const {
  x = without_slack(std::move(x));
  Eigen::VectorXd g(data_.rows.size());
  const_cast<FormationProblem*>(this)->inequalities(x, g);
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      x[var(k, i) + kE] = margin;
      if (has_fallback_slack_) x[fallback_slack(k, i)] = margin;
    }
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const int slack = slack_of(data_.rows[r]);
    if (slack >= 0) x[slack] = std::max(x[slack], g[static_cast<int>(r)] + margin);
  }
}

void FormationProblem::variable_bounds(Eigen::Ref<Eigen::VectorXd> lower,
                                       Eigen::Ref<Eigen::VectorXd> upper) const {
  lower.setConstant(-solver::kInfinity);
  upper.setConstant(solver::kInfinity);
  const VehicleLimits& L = data_.limits;
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      const int o = var(k, i);
      double lo = L.v_min, hi = L.v_max;
      if (k == 0) {  // |Δv| against the speed flown now is a bound on v_0
        lo = std::max(lo, data_.vehicles[i].speed0 - L.dv_max);
        hi = std::min(hi, data_.vehicles[i].speed0 + L.dv_max);
        if (lo > hi) lo = hi = std::clamp(data_.vehicles[i].speed0, L.v_min, L.v_max);
      }
      lower[o + kV] = lo;
      upper[o + kV] = hi;
      lower[o + kOmega] = -L.yaw_rate_max();
      upper[o + kOmega] = L.yaw_rate_max();
      lower[o + kVz] = -L.climb_rate_max;
      upper[o + kVz] = L.climb_rate_max;
      lower[o + kE] = 0;
      if (has_fallback_slack_) lower[fallback_slack(k, i)] = 0;
    }
}

void FormationProblem::initial_point(Eigen::Ref<Eigen::VectorXd> x) const {
  if (data_.initial_guess.size() == x.size()) {
    x = data_.initial_guess;
    return;
  }
  std::vector<double> speeds;
  for (const auto& v : data_.vehicles) speeds.push_back(v.speed0);
  x = rollout(speeds);
}

int FormationProblem::slot_p(int stage, int vehicle, int a, int b) const {
  if (a < b) std::swap(a, b);
  static constexpr int kLower[3][3] = {{0, -1, -1}, {1, 2, -1}, {3, 4, 5}};
  return block_slot_[(stage * n_ + vehicle) * 11 + 3 + kLower[a][b]];
}

void FormationProblem::build_patterns() {
  const int K = data_.horizon;
  // Equality Jacobian: per (k, i), rows px, py, pz, ψ.
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < n_; ++i) {
      const int o = var(k, i), r = eq(k, i);
      const int prev = k > 0 ? var(k - 1, i) : -1;
      // px: px_{k+1}, v_k, [px_k, ψ_k]
      jac_eq_.add(r, o + kPx);
      jac_eq_.add(r, o + kV);
      if (prev >= 0) {
        jac_eq_.add(r, prev + kPx);
        jac_eq_.add(r, prev + kPsi);
      }
      jac_eq_.add(r + 1, o + kPy);
      jac_eq_.add(r + 1, o + kV);
      if (prev >= 0) {
        jac_eq_.add(r + 1, prev + kPy);
        jac_eq_.add(r + 1, prev + kPsi);
      }
      jac_eq_.add(r + 2, o + kPz);
      jac_eq_.add(r + 2, o + kVz);
      if (prev >= 0) jac_eq_.add(r + 2, prev + kPz);
      jac_eq_.add(r + 3, o + kPsi);
      jac_eq_.add(r + 3, o + kOmega);
      if (prev >= 0) jac_eq_.add(r + 3, prev + kPsi);
    }
  // Inequality Jacobian, row by row.
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const InequalityRow& row = data_.rows[r];
    ineq_offset_.push_back(jac_ineq_.nonzeros());
    const int o = var(row.stage, row.vehicle);
    if (is_speed(row.kind)) {
      jac_ineq_.add(static_cast<int>(r), o + kV);
      jac_ineq_.add(static_cast<int>(r), var(row.stage - 1, row.vehicle) + kV);
    } else {
      for (int c = 0; c < 3; ++c) jac_ineq_.add(static_cast<int>(r), o + kPx + c);
      if (const int slack = slack_of(row); slack >= 0) jac_ineq_.add(static_cast<int>(r), slack);
      if (is_pair(row.kind))
        for (int c = 0; c < 3; ++c)
          jac_ineq_.add(static_cast<int>(r), var(row.stage, row.other) + kPx + c);
    }
  }
  // Hessian: per block u diagonal (3), position lower triangle (6), ψψ,
  // and the (v_k, ψ_k) coupling of the dynamics; cross blocks per pair.
  block_slot_.assign(static_cast<size_t>(K) * n_ * 11, -1);
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < n_; ++i) {
      const int o = var(k, i);
      int* s = &block_slot_[(k * n_ + i) * 11];
      for (int c = 0; c < 3; ++c) {
        s[c] = hess_.nonzeros();
        hess_.add(o + c, o + c);
      }
      int idx = 3;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b <= a; ++b) {
          s[idx++] = hess_.nonzeros();
          hess_.add(o + kPx + a, o + kPx + b);
        }
      s[9] = hess_.nonzeros();
      hess_.add(o + kPsi, o + kPsi);
      if (k > 0) {
        s[10] = hess_.nonzeros();
        hess_.add(o + kV, var(k - 1, i) + kPsi);
      }
    }
  // The 3 × 3 cross block between two vehicles' positions at a stage, stored
  // once as (row of the larger index, column of the smaller): its first slot.
  std::map<std::tuple<int, int, int>, int> cross_blocks;
  const auto cross_block = [&](int stage, int i, int j) {
    const int a = std::min(i, j), b = std::max(i, j);
    const auto [it, added] = cross_blocks.try_emplace(std::make_tuple(stage, a, b), hess_.nonzeros());
    if (added)
      for (int rr = 0; rr < 3; ++rr)
        for (int cc = 0; cc < 3; ++cc) hess_.add(var(stage, b) + kPx + rr, var(stage, a) + kPx + cc);
    return it->second;
  };
  pair_slot_.assign(data_.rows.size(), -1);
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const InequalityRow& row = data_.rows[r];
    if (is_pair(row.kind)) pair_slot_[r] = cross_block(row.stage, row.vehicle, row.other);
  }
  // A shield coupled to the jammer's variable: the exposure's cross block
  // between the exposed UAV's and the jammer's positions at the stage.
  exposure_slot_.assign(data_.exposure.size(), -1);
  for (size_t t = 0; t < data_.exposure.size(); ++t) {
    const ExposureTerm& term = data_.exposure[t];
    if (term.vehicle >= 0 && term.jammer_vehicle >= 0)
      exposure_slot_[t] = cross_block(term.stage, term.vehicle, term.jammer_vehicle);
  }
}

namespace {
// Whether the term is the frozen shield's (or no shield's): a function of
// the exposed vehicle's position alone.
bool frozen(const ExposureTerm& term) { return term.vehicle >= 0 && term.jammer_vehicle < 0; }
}  // namespace

ExposureTerm site_exposure_term(const Threat& site) {
  ExposureTerm term;
  term.site = site.position;
  term.range = site.range;
  term.cos_aperture = std::cos(site.aperture_deg * M_PI / 180.0);
  return term;
}

Eigen::Vector3d FormationProblem::exposed_position(const Eigen::VectorXd& x, const ExposureTerm& term) const {
  return term.vehicle >= 0 ? position(x, term.stage, term.vehicle) : term.exposed;
}
Eigen::Vector3d FormationProblem::shield_position(const Eigen::VectorXd& x, const ExposureTerm& term) const {
  return term.jammer_vehicle >= 0 ? position(x, term.stage, term.jammer_vehicle) : term.jammer;
}
double FormationProblem::exposure_value(const Eigen::VectorXd& x, const ExposureTerm& term) const {
  if (frozen(term)) return exposure<Derivatives::kValue>(term, position(x, term.stage, term.vehicle)).value;
  ExposureTerm at = term;
  at.jammer = shield_position(x, term);
  return exposure<Derivatives::kValue>(at, exposed_position(x, term)).value;
}

// The energy model over one stage, E = (c1 v³ + c2 / v) Δt, and its
// derivatives in v: convex for v > 0, and v >= v_min > 0 is a bound. A
// point outside the bounds (some evaluations see v = 0: held or not yet
// initialised stages) is priced at half of v_min, flat below it, so that the
// term stays finite everywhere.
double FormationProblem::stage_energy(double v) const {
  v = std::max(v, 0.5 * data_.limits.v_min);
  return (data_.energy.c1 * v * v * v + data_.energy.c2 / v) * data_.dt;
}
double FormationProblem::stage_energy_dv(double v) const {
  if (v < 0.5 * data_.limits.v_min) return 0;
  return (3 * data_.energy.c1 * v * v - data_.energy.c2 / (v * v)) * data_.dt;
}
double FormationProblem::stage_energy_dv2(double v) const {
  if (v < 0.5 * data_.limits.v_min) return 0;
  return (6 * data_.energy.c1 * v + 2 * data_.energy.c2 / (v * v * v)) * data_.dt;
}

double FormationProblem::vehicle_objective(const Eigen::VectorXd& x, int i) const {
  const CostWeights& w = data_.weights;
  const PlanVehicle& veh = data_.vehicles[i];
  double f = 0;
  for (int k = 0; k < data_.horizon; ++k) {
    const int o = var(k, i);
    const Eigen::Vector3d e = x.segment<3>(o + kPx) - veh.reference[k];
    f += w.tracking * e.squaredNorm() + w.speed * x[o + kV] * x[o + kV] +
         w.turn * x[o + kOmega] * x[o + kOmega] + w.climb * x[o + kVz] * x[o + kVz] +
         w.threat_violation * x[o + kE];
    if (has_fallback_slack_) f += w.threat_violation * x[fallback_slack(k, i)];
    if (w.energy > 0) f += w.energy * stage_energy(x[o + kV]);
  }
  for (const auto& term : data_.exposure)
    if (term.vehicle == i) f += w.missile_exposure * exposure_value(x, term);
  return veh.weight * f;
}

bool FormationProblem::objective(const Eigen::VectorXd& x, double& value) {
  value = 0;
  for (int i = 0; i < n_; ++i) value += vehicle_objective(x, i);
  for (const auto& term : data_.exposure)
    if (term.vehicle < 0) value += term.weight * data_.weights.missile_exposure * exposure_value(x, term);
  for (const auto& term : data_.linear_costs)
    value += term.gradient.dot(x.segment<3>(var(term.stage, term.vehicle) + kPx));
  return std::isfinite(value);
}

bool FormationProblem::gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad) {
  grad.setZero();
  const CostWeights& w = data_.weights;
  for (int i = 0; i < n_; ++i) {
    const PlanVehicle& veh = data_.vehicles[i];
    for (int k = 0; k < data_.horizon; ++k) {
      const int o = var(k, i);
      grad.segment<3>(o + kPx) = 2 * veh.weight * w.tracking * (x.segment<3>(o + kPx) - veh.reference[k]);
      grad[o + kV] = 2 * veh.weight * w.speed * x[o + kV];
      // (Off unless weighted: the energy model is singular at v = 0.)
      if (w.energy > 0) grad[o + kV] += veh.weight * w.energy * stage_energy_dv(x[o + kV]);
      grad[o + kOmega] = 2 * veh.weight * w.turn * x[o + kOmega];
      grad[o + kVz] = 2 * veh.weight * w.climb * x[o + kVz];
      grad[o + kE] = veh.weight * w.threat_violation;
      if (has_fallback_slack_) grad[fallback_slack(k, i)] = veh.weight * w.threat_violation;
    }
  }
  for (const auto& term : data_.exposure) {
    if (frozen(term)) {
      const int o = var(term.stage, term.vehicle);
      const double scale = data_.vehicles[term.vehicle].weight * w.missile_exposure;
      grad.segment<3>(o + kPx) += scale * exposure<Derivatives::kGradient>(term, x.segment<3>(o + kPx)).gradient;
      continue;
    }
    const double scale = exposure_weight(term) * w.missile_exposure;
    const Scalar6d e = shielded_exposure(term, exposed_position(x, term), shield_position(x, term));
    if (term.vehicle >= 0) grad.segment<3>(var(term.stage, term.vehicle) + kPx) += scale * e.gradient.head<3>();
    if (term.jammer_vehicle >= 0)
      grad.segment<3>(var(term.stage, term.jammer_vehicle) + kPx) += scale * e.gradient.tail<3>();
  }
  for (const auto& term : data_.linear_costs) grad.segment<3>(var(term.stage, term.vehicle) + kPx) += term.gradient;
  return grad.allFinite();
}

bool FormationProblem::hessian(const Eigen::VectorXd& x, double objective_factor,
                               const Eigen::VectorXd& y_eq, const Eigen::VectorXd& y_ineq,
                               Eigen::Ref<Eigen::VectorXd> values) {
  values.setZero();
  const CostWeights& w = data_.weights;
  const double dt = data_.dt;
  auto add_p = [&](int k, int i, const Eigen::Matrix3d& H) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) values[slot_p(k, i, a, b)] += H(a, b);
  };
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      const double s = objective_factor * data_.vehicles[i].weight;
      const int* slot = &block_slot_[(k * n_ + i) * 11];
      values[slot[0]] += 2 * s * w.speed;
      if (w.energy > 0) values[slot[0]] += s * w.energy * stage_energy_dv2(x[var(k, i) + kV]);
      values[slot[1]] += 2 * s * w.turn;
      values[slot[2]] += 2 * s * w.climb;
      add_p(k, i, 2 * s * w.tracking * Eigen::Matrix3d::Identity());
      if (k > 0) {
        // Dynamics: −Δt v cos ψ_k and −Δt v sin ψ_k in rows p_x and p_y.
        const int o = var(k, i), prev = var(k - 1, i);
        const double psi = x[prev + kPsi], v = x[o + kV];
        const double wx = y_eq[eq(k, i)], wy = y_eq[eq(k, i) + 1];
        const double c = std::cos(psi), sn = std::sin(psi);
        values[slot[10]] += wx * dt * sn - wy * dt * c;
        values[block_slot_[((k - 1) * n_ + i) * 11 + 9]] += wx * dt * v * c + wy * dt * v * sn;
      }
    }
  for (size_t t = 0; t < data_.exposure.size(); ++t) {
    const ExposureTerm& term = data_.exposure[t];
    if (frozen(term)) {
      const double s = objective_factor * data_.vehicles[term.vehicle].weight * w.missile_exposure;
      add_p(term.stage, term.vehicle, s * exposure(term, x.segment<3>(var(term.stage, term.vehicle) + kPx)).hessian);
      continue;
    }
    const double s = objective_factor * exposure_weight(term) * w.missile_exposure;
    const Scalar6d e = shielded_exposure(term, exposed_position(x, term), shield_position(x, term));
    if (term.vehicle >= 0) add_p(term.stage, term.vehicle, s * e.hessian.topLeftCorner<3, 3>());
    if (term.jammer_vehicle >= 0) add_p(term.stage, term.jammer_vehicle, s * e.hessian.bottomRightCorner<3, 3>());
    if (exposure_slot_[t] >= 0) {
      // Stored as (row of the larger vehicle index, column of the smaller).
      const Eigen::Matrix3d cross = term.vehicle > term.jammer_vehicle
                                        ? Eigen::Matrix3d(e.hessian.topRightCorner<3, 3>())
                                        : Eigen::Matrix3d(e.hessian.bottomLeftCorner<3, 3>());
      for (int rr = 0; rr < 3; ++rr)
        for (int cc = 0; cc < 3; ++cc) values[exposure_slot_[t] + rr * 3 + cc] += s * cross(rr, cc);
    }
  }
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const InequalityRow& row = data_.rows[r];
    const double lam = y_ineq[static_cast<int>(r)];
    if (lam == 0) continue;
    const double inv_b2 = 1.0 / (row.bound * row.bound);
    switch (row.kind) {
      case RowKind::kSpeedIncrease:
      case RowKind::kSpeedDecrease:
      case RowKind::kHalfSpace:
        break;
      case RowKind::kTerrain: {
        const Eigen::Vector3d p = position(x, row.stage, row.vehicle);
        const SmoothValue2 S = footprints_[row.mountain].indicator(p.x(), p.y());
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        H.topLeftCorner<2, 2>() = lam * S.hessian;
        add_p(row.stage, row.vehicle, H);
        break;
      }
      case RowKind::kKeepOut:
        add_p(row.stage, row.vehicle, -2 * lam * inv_b2 * Eigen::Matrix3d::Identity());
        break;
      case RowKind::kBall:
        add_p(row.stage, row.vehicle, 2 * (lam / row.scale) * inv_b2 * Eigen::Matrix3d::Identity());
        break;
      case RowKind::kLateral:
        add_p(row.stage, row.vehicle,
              2 * lam * inv_b2 * (Eigen::Matrix3d::Identity() - row.axis * row.axis.transpose()));
        break;
      case RowKind::kPairCollision:
      case RowKind::kPairLink: {
        const double c = (row.kind == RowKind::kPairLink ? 2.0 : -2.0) * lam * inv_b2;
        add_p(row.stage, row.vehicle, c * Eigen::Matrix3d::Identity());
        add_p(row.stage, row.other, c * Eigen::Matrix3d::Identity());
        // Cross block ∂²/∂p_b∂p_a = −c I, stored as 9 entries (row p_b, col p_a).
        for (int a = 0; a < 3; ++a) values[pair_slot_[r] + a * 3 + a] += -c;
        break;
      }
      case RowKind::kAwayCone: {
        // ∂²s/∂p² = ((I − aaᵀ) − u⊥u⊥ᵀ / s²) / s: positive semidefinite, the row is convex.
        const ConeParts c = cone_parts(row, position(x, row.stage, row.vehicle));
        const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - row.axis * row.axis.transpose();
        add_p(row.stage, row.vehicle,
              (lam / row.scale) * row.cone_sin / (row.bound * c.norm) *
                  (across - c.across * c.across.transpose() / (c.norm * c.norm)));
        break;
      }
    }
  }
  return values.allFinite();
}

}  // namespace formation::model
