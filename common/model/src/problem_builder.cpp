#include "formation/model/problem_builder.h"

#include <algorithm>
#include <cmath>

#include "formation/model/reach.h"
#include "formation/model/threat_geometry.h"

namespace formation::model {

namespace {

// When a distance constraint is violated by the previous plan (a threat
// appeared, a jammer moved away), the bound is relaxed to what that plan
// achieves plus this much per stage, so the problem stays feasible and the
// UAV moves out over a few steps instead of failing (docs/model.md).
// Recovery grows like k² because a vehicle turning at its rate limit
// moves sideways like that (v ω k² Δt² / 2 ≈ 0.7 k² m at 40 m/s, 2°/s).
constexpr double kRecoveryPerStage2 = 0.25;  // [m]

double reach(const Scenario& s) {
  return s.limits.v_max * s.time.horizon * s.time.dt + 500.0;
}

std::vector<JammerPosition> jammers_at(const WorldSnapshot& w, const std::vector<int>& visible, int k) {
  std::vector<JammerPosition> out;
  const double dt = w.scenario->time.dt;
  for (int j : visible) {
    if (w.scenario->uavs[j].role == Role::kReconnaissance) continue;
    out.push_back({j, planned_position(w.plans[j], k, w.states[j], dt), w.states[j].alive});
  }
  return out;
}

PlanVehicle make_vehicle(const WorldSnapshot& w, int u, Policy policy) {
  const Scenario& s = *w.scenario;
  PlanVehicle v;
  v.uav_index = u;
  v.id = s.uavs[u].id;
  v.state0 = w.states[u].pose;
  v.speed0 = w.states[u].speed;
  v.weight = s.uavs[u].weight;
  for (int k = 0; k < s.time.horizon; ++k) {
    const double tk = w.t + (k + 1) * s.time.dt;
    v.reference.push_back(policy == Policy::kNaive || policy == Policy::kNoJamming
                              ? slot_position(s, s.uavs[u], tk)
                              : reference_position(s, s.uavs[u], tk));
  }
  return v;
}

// Rows that involve this vehicle only: |Δv|, terrain, radar keep-out, and
// the missile exposure terms. `visible`: UAVs whose plans are known.
void add_own_rows(FormationProblemData& data, const WorldSnapshot& w, int vehicle, int u,
                  const std::vector<int>& visible, Policy policy) {
  const Scenario& s = *w.scenario;
  const UavSpec& uav = s.uavs[u];
  const int K = s.time.horizon;
  const double dt = s.time.dt;
  const Eigen::Vector3d here = w.states[u].position();
  for (int k = 1; k < K; ++k) {
    data.rows.push_back({RowKind::kSpeedIncrease, k, vehicle, -1, Eigen::Vector3d::Zero(), 1, 1, -1,
                         row_tag(RowKind::kSpeedIncrease, uav.id, 0)});
    data.rows.push_back({RowKind::kSpeedDecrease, k, vehicle, -1, Eigen::Vector3d::Zero(), 1, 1, -1,
                         row_tag(RowKind::kSpeedDecrease, uav.id, 0)});
  }
  for (size_t m = 0; m < data.mountains.size(); ++m) {
    const Threat& mt = data.mountains[m];
    const double horizontal = (here.head<2>() - mt.center).norm();
    if (horizontal > mt.radius + s.safety.terrain_buffer + 300.0 + reach(s)) continue;
    const int ti = s.threat_index(mt.id);
    for (int k = 0; k < K; ++k) {
      if (!mt.active_at(w.t + (k + 1) * dt)) continue;
      data.rows.push_back({RowKind::kTerrain, k, vehicle, -1, Eigen::Vector3d::Zero(), mt.height + s.safety.terrain_clearance,
                           1, static_cast<int>(m), row_tag(RowKind::kTerrain, uav.id, ti)});
    }
  }
  if (policy == Policy::kNaive) return;
  for (size_t r = 0; r < s.threats.size(); ++r) {
    const Threat& threat = s.threats[r];
    if (threat.kind == ThreatKind::kRadar) {
      const bool jamming = policy != Policy::kNoJamming;
      const bool own_target = jamming && uav.role == Role::kRadarJammer && works_against(uav, threat.id);
      for (int k = 0; k < K; ++k) {
        const double tk = w.t + (k + 1) * dt;
        if (!threat.active_at(tk)) continue;
        const Eigen::Vector3d prev = planned_position(w.plans[u], k, w.states[u], dt);
        // The jammer keeps out of its radar's burn-through range; everyone
        // else out of the effective range, jammed or not.
        const double range = own_target ? threat.jammed_range
                             : jamming  ? radar_effective_range(s, static_cast<int>(r), prev, jammers_at(w, visible, k))
                                        : threat.range;
        if (range <= 0) continue;
        if ((here - threat.position).norm() - range > reach(s)) continue;
        data.rows.push_back({RowKind::kKeepOut, k, vehicle, -1, threat.position, range, 1, -1,
                             row_tag(RowKind::kKeepOut, uav.id, static_cast<int>(r))});
      }
    } else if (threat.kind == ThreatKind::kMissile) {
      const bool jamming = policy != Policy::kNoJamming;
      if (jamming && uav.role == Role::kMissileJammer && works_against(uav, threat.id)) continue;
      // The shield: the first live jammer of this site whose plan is known
      // (none without jamming).
      int shield = -1;
      for (int j : visible)
        if (jamming && s.uavs[j].role == Role::kMissileJammer && works_against(s.uavs[j], threat.id) &&
            w.states[j].alive) {
          shield = j;
          break;
        }
      for (int k = 0; k < K; ++k) {
        const double tk = w.t + (k + 1) * dt;
        if (!threat.active_at(tk)) continue;
        const Eigen::Vector3d prev = planned_position(w.plans[u], k, w.states[u], dt);
        if ((prev - threat.position).norm() > threat.range + 1000.0) continue;
        ExposureTerm term = site_exposure_term(threat);
        term.stage = k;
        term.vehicle = vehicle;
        term.weight = uav.weight;
        if (shield >= 0) {
          term.has_jammer = true;
          term.jammer_uav = shield;
          term.jammer = planned_position(w.plans[shield], k, w.states[shield], dt);
        }
        data.exposure.push_back(term);
      }
    }
  }
}

FormationProblemData base_data(const Scenario& s) {
  FormationProblemData data;
  data.horizon = s.time.horizon;
  data.dt = s.time.dt;
  data.limits = s.limits;
  data.weights = s.weights;
  data.energy = s.energy;
  data.terrain_buffer = s.safety.terrain_buffer;
  for (const auto& threat : s.threats)
    if (threat.kind == ThreatKind::kMountain) data.mountains.push_back(threat);
  return data;
}


// Complementarity a warm start is pushed back to: restarting at the end of
// the central path (μ → 0) stalled the next solve; 1e-3 keeps it near it.
constexpr double kWarmMu = 1e-3;
}  // namespace

double recovery(int k) { return kRecoveryPerStage2 * k * k; }

double link_requirement(const Scenario& s, double d_prev, int k) {
  const double target = s.safety.link_limit();
  if (d_prev <= target) return target;
  return std::min(s.safety.comm_range, std::max(target, d_prev - recovery(k)));
}

double collision_requirement(const Scenario& s, double d_prev, int k) {
  return std::min(s.safety.d_min, std::max(1.0, d_prev + recovery(k)));
}

Plan shift_plan(const Plan& plan, double dt) {
  if (plan.empty()) return plan;
  Plan out;
  out.t0 = plan.t0 + dt;
  out.positions.assign(plan.positions.begin() + 1, plan.positions.end());
  out.controls.assign(plan.controls.begin() + 1, plan.controls.end());
  // Extrapolate the last stage with the last control along the last direction.
  const size_t n = plan.positions.size();
  Eigen::Vector3d step = n >= 2 ? Eigen::Vector3d(plan.positions[n - 1] - plan.positions[n - 2])
                                : Eigen::Vector3d::Zero();
  out.positions.push_back(plan.positions.back() + step);
  out.controls.push_back(plan.controls.back());
  return out;
}

Plan extrapolate(const VehicleState& state, double t0, int horizon, double dt) {
  Plan plan;
  plan.t0 = t0;
  VehicleState s = state;
  const Control c{state.speed, 0, 0};
  for (int k = 0; k < horizon; ++k) {
    s = step(s, c, dt);
    plan.positions.push_back(s.position());
    plan.controls.push_back(c);
  }
  return plan;
}

WorldSnapshot initial_world(const Scenario& scenario) {
  WorldSnapshot world{&scenario, 0.0, {}, {}};
  for (const auto& uav : scenario.uavs) {
    world.states.push_back(initial_state(uav));
    world.plans.push_back(extrapolate(world.states.back(), 0.0, scenario.time.horizon, scenario.time.dt));
  }
  return world;
}

Eigen::Vector3d planned_position(const Plan& plan, int k, const VehicleState& fallback, double dt) {
  if (plan.empty()) {
    const double psi = fallback.pose[3];
    return fallback.position() +
           (k + 1) * dt * fallback.speed * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
  }
  const int n = static_cast<int>(plan.positions.size());
  if (k < n) return plan.positions[k];
  const Eigen::Vector3d step = n >= 2 ? Eigen::Vector3d(plan.positions[n - 1] - plan.positions[n - 2])
                                      : Eigen::Vector3d::Zero();
  return plan.positions.back() + (k - n + 1) * step;
}

FormationProblemData build_centralized(const WorldSnapshot& w, Policy policy,
                                       const std::function<bool(int, int)>& linkable) {
  const Scenario& s = *w.scenario;
  FormationProblemData data = base_data(s);
  std::vector<int> alive;
  for (size_t u = 0; u < s.uavs.size(); ++u)
    if (w.states[u].alive) alive.push_back(static_cast<int>(u));
  for (int u : alive) data.vehicles.push_back(make_vehicle(w, u, policy));
  for (size_t i = 0; i < alive.size(); ++i) add_own_rows(data, w, static_cast<int>(i), alive[i], alive, policy);
  // A coupled shield is the jammer's variable (every live UAV is a vehicle).
  if (s.shield == ShieldModel::kCoupled)
    for (ExposureTerm& term : data.exposure)
      if (term.has_jammer)
        term.jammer_vehicle = static_cast<int>(std::find(alive.begin(), alive.end(), term.jammer_uav) - alive.begin());

  const int K = s.time.horizon;
  const double dt = s.time.dt;
  std::vector<Eigen::Vector3d> here;
  for (int u : alive) here.push_back(w.states[u].position());
  // A pair has collision rows from the first stage at which it could meet (reach.h).
  const double near = collision_coupling_distance(s);
  for (size_t a = 0; a < alive.size(); ++a)
    for (size_t b = a + 1; b < alive.size(); ++b) {
      const int ua = alive[a], ub = alive[b];
      const int first = first_stage_within(s, w.states[ua], 0, w.states[ub], 0, near);
      if (first < 0) continue;
      for (int k = first; k < K; ++k) {
        const double d_prev = (planned_position(w.plans[ua], k, w.states[ua], dt) -
                               planned_position(w.plans[ub], k, w.states[ub], dt)).norm();
        data.rows.push_back({RowKind::kPairCollision, k, static_cast<int>(a), static_cast<int>(b), Eigen::Vector3d::Zero(),
                             collision_requirement(s, d_prev, k), 1, -1,
                             row_tag(RowKind::kPairCollision, s.uavs[ua].id, s.uavs[ub].id)});
      }
    }
  if (policy == Policy::kFormation || policy == Policy::kNoJamming) {
    const std::vector<bool> all_alive(alive.size(), true);
    const auto links = linkable ? links_in_range(here, all_alive, s.safety.comm_range,
                                                 [&](int a, int b) { return linkable(s.uavs[alive[a]].id, s.uavs[alive[b]].id); })
                                : links_in_range(here, all_alive, s.safety.comm_range);
    for (const Link& l : backbone_links(here, links)) {
      const int ua = alive[l.a], ub = alive[l.b];
      for (int k = 0; k < K; ++k) {
        const double d_prev = (planned_position(w.plans[ua], k, w.states[ua], dt) -
                               planned_position(w.plans[ub], k, w.states[ub], dt)).norm();
        data.rows.push_back({RowKind::kPairLink, k, l.a, l.b, Eigen::Vector3d::Zero(), link_requirement(s, d_prev, k), 1, -1,
                             row_tag(RowKind::kPairLink, s.uavs[ua].id, s.uavs[ub].id)});
      }
    }
  }
  return data;
}

FormationProblemData build_local(const WorldSnapshot& w, int self, const std::vector<int>& neighbours,
                                 Policy policy) {
  FormationProblemData data = base_data(*w.scenario);
  data.vehicles.push_back(make_vehicle(w, self, policy));
  std::vector<int> visible{self};
  visible.insert(visible.end(), neighbours.begin(), neighbours.end());
  add_own_rows(data, w, 0, self, visible, policy);
  return data;
}

Plan plan_of(const FormationProblem& problem, const Eigen::VectorXd& x, int vehicle, double t0) {
  Plan plan;
  plan.t0 = t0;
  for (int k = 0; k < problem.horizon(); ++k) {
    plan.positions.push_back(problem.position(x, k, vehicle));
    const Eigen::Vector3d u = problem.control(x, k, vehicle);
    plan.controls.push_back({u[0], u[1], u[2]});
  }
  return plan;
}

solver::PrimalDualPoint map_warm_start(const FormationProblem& from,
                                       const solver::PrimalDualPoint& sol, FormationProblem& to,
                                       int shift) {
  const auto dims = to.dimensions();
  const int K = to.horizon();
  solver::PrimalDualPoint ws;
  ws.x.resize(dims.num_variables);
  ws.eq_multipliers.setZero(dims.num_equalities);
  ws.lower_bound_multipliers.setConstant(dims.num_variables, 1e-3);
  ws.upper_bound_multipliers.setConstant(dims.num_variables, 1e-3);
  std::map<int, int> from_vehicle;
  for (int i = 0; i < from.num_vehicles(); ++i) from_vehicle[from.data().vehicles[i].id] = i;
  // The cold start, for a vehicle the previous solution does not have
  // (made only then: it is a rollout and a constraint evaluation).
  Eigen::VectorXd cold;
  for (int i = 0; i < to.num_vehicles(); ++i) {
    const auto it = from_vehicle.find(to.data().vehicles[i].id);
    if (it == from_vehicle.end()) {
      if (cold.size() == 0) {
        cold.resize(dims.num_variables);
        to.initial_point(cold);
      }
      for (int k = 0; k < K; ++k) ws.x.segment<8>(to.var(k, i)) = cold.segment<8>(to.var(k, i));
      continue;
    }
    const int fi = it->second;
    // Re-integrate the shifted controls from the new start state so the
    // warm start satisfies the dynamics exactly.
    Eigen::Vector4d s = to.data().vehicles[i].state0;
    for (int k = 0; k < K; ++k) {
      const int fk = std::min(k + shift, from.horizon() - 1);
      const int fo = from.var(fk, fi), o = to.var(k, i);
      const Eigen::Vector3d u = sol.x.segment<3>(fo);
      s += to.data().dt * Eigen::Vector4d(u[0] * std::cos(s[3]), u[0] * std::sin(s[3]), u[2], u[1]);
      ws.x.segment<3>(o) = u;
      ws.x.segment<4>(o + FormationProblem::kPx) = s;
      ws.eq_multipliers.segment<4>(to.eq(k, i)) = sol.eq_multipliers.segment<4>(from.eq(fk, fi));
      ws.lower_bound_multipliers.segment<8>(o) = sol.lower_bound_multipliers.segment<8>(fo);
      ws.upper_bound_multipliers.segment<8>(o) = sol.upper_bound_multipliers.segment<8>(fo);
    }
  }
  // Keep the first-stage speed inside its (|Δv|-tightened) bounds.
  Eigen::VectorXd lo(dims.num_variables), hi(dims.num_variables);
  to.variable_bounds(lo, hi);
  ws.x = ws.x.cwiseMax(lo).cwiseMin(hi);
  to.fit_elastic(ws.x);

  // The previous rows by (tag, stage), sorted for binary search; of rows
  // with the same key the last one counts.
  using RowKey = std::pair<RowTag, int>;
  std::vector<std::pair<RowKey, int>> from_row;
  const auto& frows = from.data().rows;
  from_row.reserve(frows.size());
  for (size_t r = 0; r < frows.size(); ++r) from_row.push_back({{frows[r].tag, frows[r].stage}, static_cast<int>(r)});
  std::stable_sort(from_row.begin(), from_row.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  auto previous_row = [&](const RowKey& key) {
    auto it = std::upper_bound(from_row.begin(), from_row.end(), key,
                               [](const RowKey& k, const auto& e) { return k < e.first; });
    return it != from_row.begin() && (it - 1)->first == key ? (it - 1)->second : -1;
  };
  Eigen::VectorXd g(dims.num_inequalities);
  to.inequalities(ws.x, g);
  ws.ineq_multipliers.resize(dims.num_inequalities);
  ws.slacks.resize(dims.num_inequalities);
  const auto& rows = to.data().rows;
  for (size_t r = 0; r < rows.size(); ++r) {
    const int ri = static_cast<int>(r);
    const int previous = previous_row({rows[r].tag, std::min(rows[r].stage + shift, from.horizon() - 1)});
    // Slack from the new constraint values; multipliers carried over but
    // kept off zero so the barrier restarts near the central path
    // (complementarity >= kWarmMu) rather than at its end.
    const double slack = std::max(-g[ri], 1e-4);
    ws.slacks[ri] = slack;
    const double carried = previous >= 0 ? sol.ineq_multipliers[previous] : 0.0;
    ws.ineq_multipliers[ri] = std::max(carried, kWarmMu / slack);
  }
  return ws;
}

solver::PrimalDualPoint primal_warm_start(FormationProblem& to, Eigen::VectorXd x) {
  const auto dims = to.dimensions();
  solver::PrimalDualPoint ws;
  Eigen::VectorXd lo(dims.num_variables), hi(dims.num_variables);
  to.variable_bounds(lo, hi);
  ws.x = x.cwiseMax(lo).cwiseMin(hi);
  to.fit_elastic(ws.x);
  ws.eq_multipliers.setZero(dims.num_equalities);
  ws.lower_bound_multipliers.setConstant(dims.num_variables, 1e-3);
  ws.upper_bound_multipliers.setConstant(dims.num_variables, 1e-3);
  Eigen::VectorXd g(dims.num_inequalities);
  to.inequalities(ws.x, g);
  ws.slacks = (-g).cwiseMax(1e-4);
  ws.ineq_multipliers = (kWarmMu * ws.slacks.cwiseInverse()).eval();
  return ws;
}

}  // namespace formation::model
