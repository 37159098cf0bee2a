#include "mpc_problem.h"

#include <cmath>
#include <numbers>

namespace formation::testing {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Unicycle-plus-altitude step of §3.
Eigen::Vector4d propagate(const Eigen::Vector4d& s, double v, double omega, double vz, double dt) {
  return {s[0] + dt * v * std::cos(s[3]), s[1] + dt * v * std::sin(s[3]), s[2] + dt * vz,
          s[3] + dt * omega};
}

}  // namespace

MpcProblemConfig single_agent_benchmark(int horizon) {
  MpcProblemConfig c;
  c.horizon = horizon;
  MpcVehicle v;
  v.state0 = {0.0, 0.0, 1500.0, 0.0};
  v.speed0 = 40.0;
  v.ref_start = {0.0, 200.0, 1500.0};  // slot 200 m to the left: a turn is needed
  v.ref_velocity = {45.0, 0.0, 0.0};   // and a speed change
  c.vehicles.push_back(v);
  // A ground radar whose keep-out ball covers the reference path at 1500 m.
  c.radars.push_back({Eigen::Vector3d(700.0, 300.0, 0.0), 1600.0});
  // Neighbour 1 flies alongside, close enough for collision avoidance to
  // matter; neighbour 2 is far south, at the edge of link range.
  for (const double y : {120.0, -9300.0}) {
    MpcNeighbourPlan plan;
    for (int k = 1; k <= horizon; ++k)
      plan.positions.emplace_back(20.0 + 45.0 * k * c.dt, y, 1500.0);
    c.neighbours.push_back(plan);
  }
  return c;
}

MpcProblemConfig six_uav_benchmark(int horizon) {
  MpcProblemConfig c;
  c.horizon = horizon;
  const double slots[6][2] = {{0, 0}, {-300, 250}, {-300, -250}, {-600, 500}, {-600, 0},
                              {-600, -500}};
  for (const auto& s : slots) {
    MpcVehicle v;
    v.state0 = {s[0] - 100.0, 0.8 * s[1], 1500.0, 0.0};  // off-slot: reconfiguration needed
    v.speed0 = 40.0;
    v.ref_start = {s[0], s[1], 1500.0};
    v.ref_velocity = {45.0, 0.0, 0.0};
    c.vehicles.push_back(v);
  }
  c.radars.push_back({Eigen::Vector3d(500.0, 300.0, 0.0), 1600.0});
  c.links = {{0, 1}, {0, 2}, {1, 3}, {1, 4}, {2, 5}};
  return c;
}

MpcProblem::MpcProblem(MpcProblemConfig config) : config_(std::move(config)) {
  horizon_ = config_.horizon;
  num_vehicles_ = static_cast<int>(config_.vehicles.size());
  for (int a = 0; a < num_vehicles_; ++a)
    for (int b = a + 1; b < num_vehicles_; ++b) coupled_pairs_.emplace_back(a, b);
  const int radars = static_cast<int>(config_.radars.size());
  const int neighbours = static_cast<int>(config_.neighbours.size());
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      rows_.push_back({Kind::kSpeedUp, k, i, -1});
      rows_.push_back({Kind::kSpeedDown, k, i, -1});
      for (int r = 0; r < radars; ++r) rows_.push_back({Kind::kRadar, k, i, r});
      for (int j = 0; j < neighbours; ++j) {
        rows_.push_back({Kind::kNeighbourCollision, k, i, j});
        rows_.push_back({Kind::kNeighbourLink, k, i, j});
      }
    }
    for (const auto& [a, b] : coupled_pairs_) rows_.push_back({Kind::kPairCollision, k, a, b});
    for (const auto& [a, b] : config_.links) rows_.push_back({Kind::kPairLink, k, a, b});
  }
  ineq_per_stage_ = horizon_ > 0 ? static_cast<int>(rows_.size()) / horizon_ : 0;
  build_patterns();
}

solver::ProblemDimensions MpcProblem::dimensions() const {
  return {7 * horizon_ * num_vehicles_, 4 * horizon_ * num_vehicles_,
          static_cast<int>(rows_.size())};
}

Eigen::Vector3d MpcProblem::reference(int i, int k) const {
  const MpcVehicle& v = config_.vehicles[static_cast<size_t>(i)];
  return v.ref_start + v.ref_velocity * (config_.dt * (k + 1));
}

void MpcProblem::variable_bounds(Eigen::Ref<Eigen::VectorXd> lower,
                                 Eigen::Ref<Eigen::VectorXd> upper) const {
  lower.setConstant(-solver::kInfinity);
  upper.setConstant(solver::kInfinity);
  const double omega = config_.yaw_rate_max_deg * kDegToRad;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      lower[b + kV] = config_.v_min;
      upper[b + kV] = config_.v_max;
      lower[b + kOmega] = -omega;
      upper[b + kOmega] = omega;
      lower[b + kVz] = -config_.climb_rate_max;
      upper[b + kVz] = config_.climb_rate_max;
    }
  }
}

void MpcProblem::initial_point(Eigen::Ref<Eigen::VectorXd> x) const {
  // Coast: hold the current speed and heading (dynamically feasible).
  for (int i = 0; i < num_vehicles_; ++i) {
    const MpcVehicle& veh = config_.vehicles[static_cast<size_t>(i)];
    Eigen::Vector4d s = veh.state0;
    const double v = std::clamp(veh.speed0, config_.v_min, config_.v_max);
    for (int k = 0; k < horizon_; ++k) {
      s = propagate(s, v, 0.0, 0.0, config_.dt);
      const int b = var(k, i);
      x[b + kV] = v;
      x[b + kOmega] = 0.0;
      x[b + kVz] = 0.0;
      x.segment<4>(b + kPx) = s;
    }
  }
}

void MpcProblem::build_patterns() {
  // Each pattern is built in exactly the order its values are written below.
  jac_eq_ = {};
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int r = (k * num_vehicles_ + i) * 4, b = var(k, i);
      const int p = k > 0 ? var(k - 1, i) : -1;
      for (int c = 0; c < 4; ++c) {
        jac_eq_.add(r + c, b + kPx + c);
        if (p >= 0) jac_eq_.add(r + c, p + kPx + c);
      }
      jac_eq_.add(r + 0, b + kV);
      jac_eq_.add(r + 1, b + kV);
      if (p >= 0) {
        jac_eq_.add(r + 0, p + kPsi);
        jac_eq_.add(r + 1, p + kPsi);
      }
      jac_eq_.add(r + 2, b + kVz);
      jac_eq_.add(r + 3, b + kOmega);
    }
  }
  jac_ineq_ = {};
  for (size_t row = 0; row < rows_.size(); ++row) {
    const Row& w = rows_[row];
    const int rr = static_cast<int>(row);
    switch (w.kind) {
      case Kind::kSpeedUp:
      case Kind::kSpeedDown:
        jac_ineq_.add(rr, var(w.k, w.i) + kV);
        if (w.k > 0) jac_ineq_.add(rr, var(w.k - 1, w.i) + kV);
        break;
      case Kind::kRadar:
      case Kind::kNeighbourCollision:
      case Kind::kNeighbourLink:
        for (int c = 0; c < 3; ++c) jac_ineq_.add(rr, var(w.k, w.i) + kPx + c);
        break;
      case Kind::kPairCollision:
      case Kind::kPairLink:
        for (int c = 0; c < 3; ++c) jac_ineq_.add(rr, var(w.k, w.i) + kPx + c);
        for (int c = 0; c < 3; ++c) jac_ineq_.add(rr, var(w.k, w.j) + kPx + c);
        break;
    }
  }
  hess_ = {};
  const int n = dimensions().num_variables;
  hess_diag_.assign(static_cast<size_t>(n), -1);
  for (int v = 0; v < n; ++v) {
    hess_diag_[static_cast<size_t>(v)] = hess_.nonzeros();
    hess_.add(v, v);
  }
  hess_vpsi_.assign(static_cast<size_t>(horizon_ * num_vehicles_), -1);
  for (int k = 1; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      hess_vpsi_[static_cast<size_t>(k * num_vehicles_ + i)] = hess_.nonzeros();
      hess_.add(var(k, i) + kV, var(k - 1, i) + kPsi);  // row > col
    }
  }
  hess_pair_.assign(static_cast<size_t>(horizon_) * coupled_pairs_.size(), {});
  for (int k = 0; k < horizon_; ++k) {
    for (size_t q = 0; q < coupled_pairs_.size(); ++q) {
      const auto [a, b] = coupled_pairs_[q];
      auto& slots = hess_pair_[static_cast<size_t>(k) * coupled_pairs_.size() + q];
      for (int c = 0; c < 3; ++c) {
        slots.push_back(hess_.nonzeros());
        hess_.add(var(k, b) + kPx + c, var(k, a) + kPx + c);
      }
    }
  }
}

bool MpcProblem::objective(const Eigen::VectorXd& x, double& value) {
  const auto& c = config_;
  value = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      value += c.w_track * (x.segment<3>(b + kPx) - reference(i, k)).squaredNorm() +
               c.w_speed * std::pow(x[b + kV] - c.v_ref, 2) + c.w_turn * std::pow(x[b + kOmega], 2) +
               c.w_climb * std::pow(x[b + kVz], 2);
    }
  }
  return true;
}

bool MpcProblem::gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad) {
  const auto& c = config_;
  grad.setZero();
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      grad.segment<3>(b + kPx) = 2.0 * c.w_track * (x.segment<3>(b + kPx) - reference(i, k));
      grad[b + kV] = 2.0 * c.w_speed * (x[b + kV] - c.v_ref);
      grad[b + kOmega] = 2.0 * c.w_turn * x[b + kOmega];
      grad[b + kVz] = 2.0 * c.w_climb * x[b + kVz];
    }
  }
  return true;
}

bool MpcProblem::equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) {
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      const Eigen::Vector4d prev =
          k > 0 ? Eigen::Vector4d(x.segment<4>(var(k - 1, i) + kPx))
                : config_.vehicles[static_cast<size_t>(i)].state0;
      const Eigen::Vector4d next =
          propagate(prev, x[b + kV], x[b + kOmega], x[b + kVz], config_.dt);
      h.segment<4>((k * num_vehicles_ + i) * 4) = x.segment<4>(b + kPx) - next;
    }
  }
  return true;
}

bool MpcProblem::equality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> values) {
  const double dt = config_.dt;
  int e = 0;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      const bool has_prev = k > 0;
      const double psi = has_prev ? x[var(k - 1, i) + kPsi]
                                  : config_.vehicles[static_cast<size_t>(i)].state0[3];
      const double v = x[b + kV], cs = std::cos(psi), sn = std::sin(psi);
      for (int c = 0; c < 4; ++c) {
        values[e++] = 1.0;
        if (has_prev) values[e++] = -1.0;
      }
      values[e++] = -dt * cs;  // ∂h_px/∂v
      values[e++] = -dt * sn;  // ∂h_py/∂v
      if (has_prev) {
        values[e++] = dt * v * sn;   // ∂h_px/∂ψ_k
        values[e++] = -dt * v * cs;  // ∂h_py/∂ψ_k
      }
      values[e++] = -dt;  // ∂h_pz/∂v_z
      values[e++] = -dt;  // ∂h_ψ/∂ω
    }
  }
  return true;
}

bool MpcProblem::inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) {
  const auto& c = config_;
  const double d2 = c.d_min * c.d_min, l2 = c.link_range * c.link_range;
  for (size_t row = 0; row < rows_.size(); ++row) {
    const Row& w = rows_[row];
    const int b = var(w.k, w.i);
    const double v_prev = w.k > 0 ? x[var(w.k - 1, w.i) + kV]
                                  : c.vehicles[static_cast<size_t>(w.i)].speed0;
    const Eigen::Vector3d p = x.segment<3>(b + kPx);
    double value = 0.0;
    switch (w.kind) {
      case Kind::kSpeedUp: value = x[b + kV] - v_prev - c.dv_max; break;
      case Kind::kSpeedDown: value = v_prev - x[b + kV] - c.dv_max; break;
      case Kind::kRadar: {
        const MpcRadar& r = c.radars[static_cast<size_t>(w.j)];
        value = 1.0 - (p - r.center).squaredNorm() / (r.range * r.range);
        break;
      }
      case Kind::kNeighbourCollision:
        value = 1.0 - (p - c.neighbours[static_cast<size_t>(w.j)].positions[static_cast<size_t>(w.k)])
                              .squaredNorm() / d2;
        break;
      case Kind::kNeighbourLink:
        value = (p - c.neighbours[static_cast<size_t>(w.j)].positions[static_cast<size_t>(w.k)])
                    .squaredNorm() / l2 - 1.0;
        break;
      case Kind::kPairCollision:
        value = 1.0 - (p - x.segment<3>(var(w.k, w.j) + kPx)).squaredNorm() / d2;
        break;
      case Kind::kPairLink:
        value = (p - x.segment<3>(var(w.k, w.j) + kPx)).squaredNorm() / l2 - 1.0;
        break;
    }
    g[static_cast<Eigen::Index>(row)] = value;
  }
  return true;
}

bool MpcProblem::inequality_jacobian(const Eigen::VectorXd& x,
                                     Eigen::Ref<Eigen::VectorXd> values) {
  const auto& c = config_;
  const double d2 = c.d_min * c.d_min, l2 = c.link_range * c.link_range;
  int e = 0;
  for (const Row& w : rows_) {
    const int b = var(w.k, w.i);
    const Eigen::Vector3d p = x.segment<3>(b + kPx);
    auto emit3 = [&](const Eigen::Vector3d& d) {
      for (int q = 0; q < 3; ++q) values[e++] = d[q];
    };
    switch (w.kind) {
      case Kind::kSpeedUp:
        values[e++] = 1.0;
        if (w.k > 0) values[e++] = -1.0;
        break;
      case Kind::kSpeedDown:
        values[e++] = -1.0;
        if (w.k > 0) values[e++] = 1.0;
        break;
      case Kind::kRadar: {
        const MpcRadar& r = c.radars[static_cast<size_t>(w.j)];
        emit3(-2.0 * (p - r.center) / (r.range * r.range));
        break;
      }
      case Kind::kNeighbourCollision:
        emit3(-2.0 * (p - c.neighbours[static_cast<size_t>(w.j)].positions[static_cast<size_t>(w.k)]) / d2);
        break;
      case Kind::kNeighbourLink:
        emit3(2.0 * (p - c.neighbours[static_cast<size_t>(w.j)].positions[static_cast<size_t>(w.k)]) / l2);
        break;
      case Kind::kPairCollision: {
        const Eigen::Vector3d d = -2.0 * (p - x.segment<3>(var(w.k, w.j) + kPx)) / d2;
        emit3(d);
        emit3(-d);
        break;
      }
      case Kind::kPairLink: {
        const Eigen::Vector3d d = 2.0 * (p - x.segment<3>(var(w.k, w.j) + kPx)) / l2;
        emit3(d);
        emit3(-d);
        break;
      }
    }
  }
  return true;
}

bool MpcProblem::hessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& w_eq,
                         const Eigen::VectorXd& lam, Eigen::Ref<Eigen::VectorXd> values) {
  const auto& c = config_;
  const double dt = c.dt;
  values.setZero();
  auto diag = [&](int v) -> double& { return values[hess_diag_[static_cast<size_t>(v)]]; };
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < num_vehicles_; ++i) {
      const int b = var(k, i);
      for (int q = 0; q < 3; ++q) diag(b + kPx + q) += 2.0 * sigma * c.w_track;
      diag(b + kV) += 2.0 * sigma * c.w_speed;
      diag(b + kOmega) += 2.0 * sigma * c.w_turn;
      diag(b + kVz) += 2.0 * sigma * c.w_climb;
      if (k > 0) {
        // Curvature of the heading terms of h_px, h_py (§3 kinematics).
        const int psi = var(k - 1, i) + kPsi;
        const double v = x[b + kV], cs = std::cos(x[psi]), sn = std::sin(x[psi]);
        const int r = (k * num_vehicles_ + i) * 4;
        const double wx = w_eq[r + 0], wy = w_eq[r + 1];
        diag(psi) += dt * v * (wx * cs + wy * sn);
        values[hess_vpsi_[static_cast<size_t>(k * num_vehicles_ + i)]] += dt * (wx * sn - wy * cs);
      }
    }
  }
  const double d2 = c.d_min * c.d_min, l2 = c.link_range * c.link_range;
  const size_t pairs = coupled_pairs_.size();
  for (size_t row = 0; row < rows_.size(); ++row) {
    const Row& w = rows_[row];
    const double l = lam[static_cast<Eigen::Index>(row)];
    const int b = var(w.k, w.i);
    double coeff = 0.0;  // g = coeff ‖·‖² + const
    switch (w.kind) {
      case Kind::kSpeedUp:
      case Kind::kSpeedDown: continue;
      case Kind::kRadar: {
        const double r = c.radars[static_cast<size_t>(w.j)].range;
        coeff = -1.0 / (r * r);
        break;
      }
      case Kind::kNeighbourCollision: coeff = -1.0 / d2; break;
      case Kind::kNeighbourLink: coeff = 1.0 / l2; break;
      case Kind::kPairCollision: coeff = -1.0 / d2; break;
      case Kind::kPairLink: coeff = 1.0 / l2; break;
    }
    for (int q = 0; q < 3; ++q) diag(b + kPx + q) += 2.0 * l * coeff;
    if (w.kind == Kind::kPairCollision || w.kind == Kind::kPairLink) {
      const int bj = var(w.k, w.j);
      for (int q = 0; q < 3; ++q) diag(bj + kPx + q) += 2.0 * l * coeff;
      size_t pair_index = 0;
      for (; pair_index < pairs; ++pair_index)
        if (coupled_pairs_[pair_index] == std::make_pair(w.i, w.j)) break;
      const auto& slots = hess_pair_[static_cast<size_t>(w.k) * pairs + pair_index];
      for (int q = 0; q < 3; ++q) values[slots[static_cast<size_t>(q)]] += -2.0 * l * coeff;
    }
  }
  return true;
}

MpcProblemConfig MpcProblem::advanced(const Eigen::VectorXd& solution) const {
  MpcProblemConfig next = config_;
  for (int i = 0; i < num_vehicles_; ++i) {
    MpcVehicle& v = next.vehicles[static_cast<size_t>(i)];
    v.state0 = solution.segment<4>(var(0, i) + kPx);
    v.speed0 = solution[var(0, i) + kV];
    v.ref_start += v.ref_velocity * config_.dt;
  }
  for (auto& plan : next.neighbours) {
    const auto& p = plan.positions;
    std::vector<Eigen::Vector3d> shifted(p.begin() + 1, p.end());
    shifted.push_back(p.size() >= 2 ? Eigen::Vector3d(2.0 * p.back() - p[p.size() - 2]) : p.back());
    plan.positions = shifted;
  }
  return next;
}

solver::PrimalDualPoint MpcProblem::shifted(const solver::PrimalDualPoint& s) const {
  solver::PrimalDualPoint out = s;
  auto shift = [](Eigen::VectorXd& v, int block) {
    const Eigen::Index n = v.size();
    if (n <= block) return;
    v.head(n - block) = Eigen::VectorXd(v.tail(n - block));  // last block kept as is
  };
  const int xb = 7 * num_vehicles_;
  shift(out.x, xb);
  shift(out.lower_bound_multipliers, xb);
  shift(out.upper_bound_multipliers, xb);
  shift(out.eq_multipliers, 4 * num_vehicles_);
  shift(out.ineq_multipliers, ineq_per_stage_);
  shift(out.slacks, ineq_per_stage_);
  // Extrapolate the last stage's state with its (repeated) control.
  for (int i = 0; i < num_vehicles_ && horizon_ >= 2; ++i) {
    const int last = var(horizon_ - 1, i), before = var(horizon_ - 2, i);
    const Eigen::Vector4d s_prev = out.x.segment<4>(before + kPx);
    out.x.segment<4>(last + kPx) =
        propagate(s_prev, out.x[last + kV], out.x[last + kOmega], out.x[last + kVz], config_.dt);
  }
  return out;
}

}  // namespace formation::testing
