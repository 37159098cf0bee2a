#include "formation/planning/local_planner.h"

#include <algorithm>
#include <cmath>

#include "formation/model/communication_graph.h"
#include "formation/model/reach.h"
#include "formation/planning/coupling.h"
#include "formation/planning/round_problem.h"
#include "formation/planning/shield_coupling.h"

namespace formation::planning {

solver::SolverSettings solver_settings_for(const model::Scenario& scenario) {
  solver::SolverSettings settings = solver::SolverSettings::paper();
  settings.max_iterations = scenario.solver.max_iter;
  settings.tolerance = scenario.solver.tol;
  settings.acceptable_tolerance = std::max(settings.acceptable_tolerance, scenario.solver.tol);
  // Unit multipliers, not the central path: with the central path the
  // 600 m crossing's cold elastic attempts found plans that flew two UAVs
  // to 66.6 m against d_min = 100 m (docs/solver.md, "Starting point").
  settings.cold_multipliers = solver::ColdMultipliers::kUnit;
  return settings;
}

solver::SolverSettings joint_solver_settings_for(const model::Scenario& scenario) {
  solver::SolverSettings settings = solver_settings_for(scenario);
  settings.cold_multipliers = solver::ColdMultipliers::kCentralPath;
  return settings;
}

model::Plan plan_as_of(const PlanMessage& m, int step, double dt) {
  model::Plan received, plan;
  received.positions = m.positions;
  plan.t0 = step * dt;  // the step it is aligned to
  const int lag = std::max(0, step - m.step);
  const model::VehicleState unused;
  for (size_t k = 0; k < received.positions.size(); ++k)
    plan.positions.push_back(model::planned_position(received, static_cast<int>(k) + lag, unused, dt));
  return plan;
}

Eigen::Vector3d held_position(const model::Plan& plan, int step, int k, double dt,
                              const model::VehicleState& fallback) {
  const int held = std::max(0, static_cast<int>(std::lround((step * dt - plan.t0) / dt)));
  return model::planned_position(plan, k + held, fallback, dt);
}

model::Plan plan_held_to(const model::Plan& plan, int step, double dt, const model::VehicleState& fallback) {
  if (plan.empty() || std::lround((step * dt - plan.t0) / dt) <= 0) return plan;
  model::Plan out;
  out.t0 = step * dt;
  for (size_t k = 0; k < plan.positions.size(); ++k)
    out.positions.push_back(held_position(plan, step, static_cast<int>(k), dt, fallback));
  return out;
}

namespace {

bool is_round(int step, int round, int want_step, int want_round) { return step == want_step && round == want_round; }
bool after(int step, int round, int want_step, int want_round) {
  return step > want_step || (step == want_step && round > want_round);
}

const CouplingPrice* find_coupling(const PriceMessage* m, int other, CouplingKind kind) {
  if (!m) return nullptr;
  for (const auto& c : m->couplings)
    if (c.other == other && c.kind == kind) return &c;
  return nullptr;
}

void shift_stages(std::vector<double>& v) {
  if (v.size() < 2) return;
  std::rotate(v.begin(), v.begin() + 1, v.end());
  v.back() = v[v.size() - 2];
}

// Tags of the rows a coupling puts in a local problem (warm starts match
// rows by tag and stage): the link's half-space row is of kBall's family
// (model::RowTag), so a pair's guard ball and its split share multipliers.
model::RowTag split_tag(CouplingKind kind, int self, int other) {
  return model::row_tag(kind == CouplingKind::kCollision ? model::RowKind::kHalfSpace : model::RowKind::kBall, self,
                        other);
}

}  // namespace

LocalPlanner::LocalPlanner(const model::Scenario& scenario, int id, PlannerSettings settings)
    : s_(scenario), id_(id), self_(scenario.uav_index(id)), settings_(std::move(settings)),
      solver_(settings_.solver),
      scope_(scenario.limits, scenario.time.dt, scenario.safety.comm_range) {
  if (self_ < 0) throw std::invalid_argument("no UAV with id " + std::to_string(id) + " in the scenario");
  model::WorldSnapshot initial = model::initial_world(s_);
  states_ = std::move(initial.states);
  plans_ = std::move(initial.plans);
}

void LocalPlanner::set_threats(std::vector<model::Threat> threats) {
  s_.threats = std::move(threats);
  previous_.reset();  // the rows changed: a cold start is cheaper than mapping
}

void LocalPlanner::resume(const model::VehicleState& state, int step) {
  model::VehicleState& v = states_[self_];
  v = state;
  plans_[self_] = model::extrapolate(v, step * s_.time.dt, s_.time.horizon, s_.time.dt);
  previous_.reset();
  step_plans_of_ = -1;
  step_ = step;
}

void LocalPlanner::set_assignment(const mission::Assignment& assignment) {
  mission::apply_assignment(assignment, s_);
  epoch_ = assignment.epoch;
}

PriceMessage LocalPlanner::make_price_message(int round) const {
  PriceMessage m;
  m.id = id_;
  m.step = step_;
  m.round = round;
  m.epoch = epoch_;
  const int K = s_.time.horizon;
  for (const auto& [key, share] : shares_) {
    CouplingPrice c;
    c.other = key.other;
    c.kind = key.kind;
    c.share = share;
    const auto it = prices_.find(key);
    c.price = it != prices_.end() ? it->second : std::vector<double>(K, 0.0);
    m.couplings.push_back(std::move(c));
  }
  return m;
}

LocalPlanner::Round0 LocalPlanner::open_step(int step) {
  step_ = step;
  Round0 out;
  const model::VehicleState& v = states_[self_];
  out.state.id = id_;
  out.state.step = step;
  out.state.round = 0;
  out.state.position = v.position();
  out.state.heading = v.pose[3];
  out.state.speed = v.speed;
  out.state.alive = v.alive;
  out.state.epoch = epoch_;
  own_state_ = out.state;
  plan_msg_ = {id_, step, 0, epoch_, plans_[self_].positions};
  price_msg_ = make_price_message(0);
  out.plan = plan_msg_;
  out.prices = price_msg_;
  return out;
}

std::vector<int> LocalPlanner::begin_step(const std::map<int, StateMessage>& states, const mission::Radio& radio) {
  std::vector<int> unheard;
  heard_.clear();
  neighbours_.clear();
  heard_other_epoch_ = 0;
  neighbour_age_.clear();
  const Eigen::Vector3d here = states_[self_].position();
  // Who exchanges states this step, decided before this step's states are
  // held: the pairs out of scope sent none, and a stale state of theirs
  // must not be heard in place of the fresh one the radio would have
  // refused (state_scope.h).
  in_scope_.clear();
  for (const auto& uav : s_.uavs) {
    if (uav.id == id_) continue;
    if (radio.is_dead(uav.id)) scope_.forget(uav.id);
    if (scope_.exchanges(uav.id, step_)) in_scope_.insert(uav.id);
  }
  for (const auto& [id, st] : states) {
    const int u = s_.uav_index(id);
    if (u < 0 || u == self_ || !in_scope_.count(id) || !check_state(st, id).empty()) continue;
    // Both round-0 states of this step reached both sides: the pair's next
    // scope decisions start from them (the radio's losses are the same
    // function on either side).
    if (st.step == step_ && st.round == 0 && !radio.drops(id, id_, mission::Channel::kState, step_, 0))
      scope_.held(step_, own_state_, st);
    // Older than a horizon: whatever plan it flew is over; not heard.
    if (step_ - st.step > s_.time.horizon) continue;
    if (!radio.hears(id_, here, st.id, st.alive, st.position)) {
      unheard.push_back(id);
      continue;
    }
    states_[u].pose << st.position, st.heading;
    states_[u].speed = st.speed;
    states_[u].alive = st.alive;
    heard_[id] = (st.position - here).norm();
    heard_other_epoch_ += st.epoch != epoch_;
    neighbour_age_[u] = std::max(0, step_ - st.step);
    neighbours_.push_back(u);
  }
  std::sort(neighbours_.begin(), neighbours_.end());

  // Which couplings exist this step: both sides decide from the same two
  // round-0 states (and the same cut set), so they agree.
  couplings_.clear();
  std::vector<Eigen::Vector3d> pos{here};
  std::vector<int> ids{id_};
  for (int u : neighbours_) {
    pos.push_back(states_[u].position());
    ids.push_back(s_.uavs[u].id);
  }
  // Collision: the pair could come within the coupling distance over the
  // horizon (model/reach.h), a neighbour's older state propagated for its age.
  const double near = model::collision_coupling_distance(s_);
  for (size_t n = 0; n < neighbours_.size(); ++n) {
    const int u = neighbours_[n];
    const int first = model::first_stage_within(s_, states_[self_], 0, states_[u], neighbour_age_.at(u), near);
    if (first >= 0) couplings_[{ids[n + 1], CouplingKind::kCollision}] = {u, id_ < ids[n + 1], first};
  }
  if (settings_.policy == model::Policy::kFormation) {
    const std::vector<bool> all_alive(pos.size(), true);
    const auto links = model::links_in_range(pos, all_alive, s_.safety.comm_range,
                                             [&](int a, int b) { return !radio.is_cut(ids[a], ids[b]); });
    for (const model::Link& l : model::backbone_links(pos, links))
      if (l.a == 0) couplings_[{ids[l.b], CouplingKind::kLink}] = {neighbours_[l.b - 1], id_ < ids[l.b], 0};
  }
  // Shares and prices follow the couplings: new ones start even.
  const int K = s_.time.horizon;
  for (auto it = shares_.begin(); it != shares_.end();)
    it = couplings_.count(it->first) ? std::next(it) : shares_.erase(it);
  for (auto it = prices_.begin(); it != prices_.end();)
    it = couplings_.count(it->first) ? std::next(it) : prices_.erase(it);
  for (const auto& [key, c] : couplings_) {
    if (!shares_.count(key)) shares_[key].assign(K, 0.5);
    if (!prices_.count(key)) prices_[key].assign(K, 0.0);
  }
  decide_delivery(states, radio);
  return unheard;
}

namespace {
bool is_jammer(const model::UavSpec& uav) { return uav.role != model::Role::kReconnaissance; }
bool is_missile_jammer(const model::UavSpec& uav) { return uav.role == model::Role::kMissileJammer; }
}  // namespace

void LocalPlanner::decide_delivery(const std::map<int, StateMessage>& states, const mission::Radio& radio) {
  awaited_.clear();
  recipients_.clear();
  // A coupled shield: a missile jammer reads every UAV it hears (their
  // exposure to its site is in its cost), and every UAV sends to it, as
  // every UAV reads the jammers it hears and a jammer sends to everyone.
  const bool shield_reader = shield_coupled() && is_missile_jammer(s_.uavs[self_]);
  for (int u : neighbours_) {
    const int id = s_.uavs[u].id;
    if (shield_reader || is_jammer(s_.uavs[u]) || couplings_.count({id, CouplingKind::kCollision}) ||
        couplings_.count({id, CouplingKind::kLink}))
      awaited_.insert(id);
  }
  // A receiver's view of this step can differ from ours only where a
  // round-0 state of this step was lost to one of the two (the radio's
  // losses are the same function on every side, radio.h), or where we lack
  // its state of this step (then we cannot know what it decides).
  const bool lossless = radio.lossless();
  const auto lost_into = [&](int receiver) {
    if (lossless) return false;
    for (const auto& uav : s_.uavs)
      if (uav.id != receiver && !radio.is_dead(uav.id) && radio.drops(receiver, uav.id, mission::Channel::kState, step_, 0))
        return true;
    return false;
  };
  const bool self_lost = lost_into(id_);
  const bool jammer = is_jammer(s_.uavs[self_]);
  for (const auto& uav : s_.uavs) {
    // Out of scope: it is not listening to us this step (state_scope.h).
    if (uav.id == id_ || radio.is_dead(uav.id) || !in_scope_.count(uav.id)) continue;
    const auto st = states.find(uav.id);
    const bool exact = st != states.end() && st->second.step == step_ && st->second.round == 0;
    if (exact && !st->second.alive) continue;  // it reported itself lost
    const bool coupled =
        couplings_.count({uav.id, CouplingKind::kCollision}) || couplings_.count({uav.id, CouplingKind::kLink});
    const bool shield = shield_coupled() && is_missile_jammer(uav);
    if (jammer || coupled || shield || !exact || self_lost || lost_into(uav.id)) recipients_.push_back(uav.id);
  }
}

std::vector<double> LocalPlanner::pair_share(const CouplingKey& key, const PriceMessage* lo,
                                             const PriceMessage* hi) const {
  const int K = s_.time.horizon;
  const bool self_is_lo = couplings_.at(key).self_is_lo;
  const int lo_id = self_is_lo ? id_ : key.other, hi_id = self_is_lo ? key.other : id_;
  const CouplingPrice* from_lo = find_coupling(lo, hi_id, key.kind);
  const CouplingPrice* from_hi = find_coupling(hi, lo_id, key.kind);
  std::vector<double> share(K);
  for (int k = 0; k < K; ++k)
    share[k] = updated_share(from_lo ? from_lo->share[k] : 0.5, from_lo ? from_lo->price[k] : 0.0,
                             from_hi ? from_hi->price[k] : 0.0);
  return share;
}

LocalPlanner::AcceptedRound LocalPlanner::accept_round(int round, const std::map<int, NeighbourRound>& heard,
                                                       RoundReport& report) const {
  AcceptedRound in;
  const int K = s_.time.horizon;
  const double dt = s_.time.dt;
  const int want_step = step_, want_round = round - 1;
  const auto refuse = [&](std::string why) {
    ++report.refused;
    report.refusals.push_back(std::move(why));
  };
  for (int u : neighbours_) {
    const int id = s_.uavs[u].id;
    // Only what was addressed to this UAV counts (awaited()): a transport may
    // deliver more, and using it would depend on when it arrived.
    if (!awaited_.count(id)) continue;
    const auto it = heard.find(id);
    const NeighbourRound* n = it != heard.end() ? &it->second : nullptr;
    const PlanMessage* last = nullptr;
    if (n && n->plan) {
      const PlanMessage& p = *n->plan;
      std::string why = check_plan(p, id, K);
      if (why.empty() && after(p.step, p.round, want_step, want_round))
        why = "plan of UAV " + std::to_string(id) + " is for step " + std::to_string(p.step) + " round " +
              std::to_string(p.round) + ", after the round asked for";
      if (!why.empty()) {
        refuse(why);
      } else {
        in.plans[u] = plan_as_of(p, step_, dt);
        // A neighbour's last round of the step stands for every later one.
        if (p.last && p.step == want_step && p.round < want_round) last = &p;
        if (is_round(p.step, p.round, want_step, want_round) || last) in.exact_plans.insert(u);
        if (!p.settled && !p.last) in.all_settled = false;
      }
    }
    if (n && n->prices) {
      const PriceMessage& m = *n->prices;
      std::string why = check_prices(m, id, K);
      if (why.empty() && after(m.step, m.round, want_step, want_round))
        why = "prices of UAV " + std::to_string(id) + " are for a round after the one asked for";
      // A coupling only the neighbour holds (RoundReport::one_sided).
      if (why.empty() && m.step == step_ && m.round >= 1)
        for (const auto& c : m.couplings)
          if (c.other == id_ && !couplings_.count({id, c.kind})) ++report.one_sided;
      if (!why.empty()) refuse(why);
      else if (is_round(m.step, m.round, want_step, want_round) || (last && m.step == last->step && m.round == last->round))
        in.exact_prices[u] = &m;
    }
    if (!in.exact(u)) {
      ++report.stale;
      in.all_settled = false;
    }
  }
  return in;
}

void LocalPlanner::add_split_rows(const CouplingKey& key, const Coupling& c, const PriceMessage* theirs,
                                  RoundProblem& problem, std::vector<double>& own_share) const {
  const int K = s_.time.horizon;
  const std::vector<Eigen::Vector3d>& q_self = plan_msg_.positions;  // round r − 1's own plan
  const PriceMessage& own_previous = price_msg_;  // round r − 1's, replaced only once this round is planned
  const std::vector<double> share_lo =
      pair_share(key, c.self_is_lo ? &own_previous : theirs, c.self_is_lo ? theirs : &own_previous);
  const CouplingPrice* their_price = find_coupling(theirs, id_, key.kind);
  own_share.resize(K);
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector3d& qj = plans_[c.neighbour].positions[k];
    const Eigen::Vector3d& q_lo = c.self_is_lo ? q_self[k] : qj;
    const Eigen::Vector3d& q_hi = c.self_is_lo ? qj : q_self[k];
    const double d_prev = (q_hi - q_lo).norm();
    own_share[k] = c.self_is_lo ? share_lo[k] : 1.0 - share_lo[k];
    if (k < c.first_stage) continue;  // the pair cannot meet before this stage: no row, no price
    model::InequalityRow row;
    row.kind = model::RowKind::kHalfSpace;
    row.stage = k;
    row.vehicle = 0;
    row.tag = split_tag(key.kind, id_, key.other);
    row.scale = s_.safety.d_min;
    if (key.kind == CouplingKind::kCollision) {
      const CollisionSplit sp = split_collision(q_lo, q_hi, model::collision_requirement(s_, d_prev, k), share_lo[k]);
      row.point = c.self_is_lo ? sp.normal : Eigen::Vector3d(-sp.normal);
      row.bound = c.self_is_lo ? sp.plane : -(sp.plane + sp.separation);
      problem.coupling_row[{row.tag, k}] = key;
      problem.data.rows.push_back(row);
    } else {
      const LinkSplit sp = split_link(q_lo, q_hi, model::link_requirement(s_, d_prev, k), share_lo[k], link_closing(k));
      // Along the link: lo may not fall back, hi may not run ahead, beyond its allowance.
      row.point = c.self_is_lo ? Eigen::Vector3d(-sp.normal) : sp.normal;
      row.bound = c.self_is_lo ? -sp.lo_min : sp.hi_max;
      problem.coupling_row[{row.tag, k}] = key;
      problem.link_rows.insert(problem.data.rows.size());
      problem.data.rows.push_back(row);
      // Across it: a trust region around its own previous plan.
      model::InequalityRow across;
      across.kind = model::RowKind::kLateral;
      across.stage = k;
      across.vehicle = 0;
      across.point = c.self_is_lo ? q_lo : q_hi;
      across.axis = sp.normal;
      across.bound = sp.lateral;
      across.tag = model::row_tag(model::RowKind::kLateral, id_, key.other);
      problem.link_rows.insert(problem.data.rows.size());
      problem.data.rows.push_back(across);
    }
    const double lambda = settings_.price_weight * (their_price ? their_price->price[k] : 0.0);
    if (lambda > 0)
      problem.data.linear_costs.push_back({k, 0, lambda * coupling_gradient(key.kind, c.self_is_lo, q_lo, q_hi)});
  }
}

void LocalPlanner::add_collision_guard(const GuardRow& guard, const Eigen::Vector3d& own_previous, int stage,
                                       int other, RoundProblem& problem) const {
  model::InequalityRow row;
  row.stage = stage;
  row.vehicle = 0;
  switch (guard.mode) {
    case GuardMode::kPin:
      row.kind = model::RowKind::kBall;
      row.point = own_previous;
      row.bound = kPinRadius;
      row.tag = model::row_tag(model::RowKind::kBall, id_, other);
      break;
    case GuardMode::kOutside:
      row.kind = model::RowKind::kHalfSpace;
      row.point = -guard.normal;
      row.bound = -guard.bound;
      row.scale = s_.safety.d_min;
      row.tag = split_tag(CouplingKind::kCollision, id_, other);
      break;
    case GuardMode::kAway: {
      row.kind = model::RowKind::kAwayCone;
      row.point = own_previous + kPinRadius * guard.normal;
      row.axis = guard.normal;
      row.bound = kPinRadius;  // the row in units of the pin: −½ cos α at P_k, as well scaled as the pin
      row.cone_sin = guard.sin_angle;
      // ε < kPinRadius cot α keeps P_k strictly inside: the row is −½ cos α there.
      const double cot = std::sqrt(1 - guard.sin_angle * guard.sin_angle) / guard.sin_angle;
      row.cone_smoothing = std::min(kPinRadius, 0.5 * kPinRadius * cot);
      row.tag = model::row_tag(model::RowKind::kAwayCone, id_, other);
      break;
    }
    case GuardMode::kInside:
      return;  // a link's mode
  }
  if (row.kind != model::RowKind::kHalfSpace) problem.collision_guard_rows.insert(problem.data.rows.size());
  problem.data.rows.push_back(row);
}

void LocalPlanner::add_guard_rows(int u, RoundProblem& problem) const {
  model::FormationProblemData& data = problem.data;
  const int K = s_.time.horizon;
  const int other = s_.uavs[u].id;
  const std::vector<Eigen::Vector3d>& q_self = plan_msg_.positions;
  const bool collision = couplings_.count({other, CouplingKind::kCollision}) > 0;
  const bool link = couplings_.count({other, CouplingKind::kLink}) > 0;
  for (int k = 0; k < K; ++k) {
    const Reach reach = neighbour_reach(states_[u], s_.limits, s_.time.dt, k, neighbour_age_.at(u));
    const GuardRow gc =
        collision ? guard_stage(CouplingKind::kCollision, q_self[k], reach, s_.safety.d_min) : GuardRow{};
    const GuardRow gl =
        link ? guard_stage(CouplingKind::kLink, q_self[k], reach, s_.safety.link_limit()) : GuardRow{};
    const bool link_pin = link && gl.mode == GuardMode::kPin;
    if (collision && !link_pin) {
      // In or near conflict with the neighbour's newest known plan (moved
      // on to this step: a plan held from an earlier step is its stages
      // later): repair, not pin or cone.
      const Eigen::Vector3d known = held_position(plans_[u], step_, k, s_.time.dt, states_[u]);
      const double d = (q_self[k] - known).norm();
      if (repairs_instead(gc.mode, d, s_.safety.d_min)) {
        const double requirement = model::collision_requirement(s_, d, k) + kRepairMargin;
        add_collision_guard(repair_stage(q_self[k], known, requirement), q_self[k], k, other, problem);
        continue;
      }
    }
    if ((collision && gc.mode == GuardMode::kPin) || link_pin) {
      add_collision_guard(GuardRow{}, q_self[k], k, other, problem);  // a pin holds both couplings
      continue;
    }
    if (collision) add_collision_guard(gc, q_self[k], k, other, problem);
    if (link) {
      model::InequalityRow row;
      row.stage = k;
      row.vehicle = 0;
      row.kind = model::RowKind::kBall;
      row.point = reach.centre;
      row.bound = gl.bound;
      row.tag = model::row_tag(model::RowKind::kBall, id_, other);
      data.rows.push_back(row);
    }
  }
}

RoundReport LocalPlanner::plan_round(int round, const std::map<int, NeighbourRound>& heard) {
  RoundReport report;
  const AcceptedRound in = accept_round(round, heard, report);
  for (const auto& [u, plan] : in.plans) plans_[u] = plan;
  // A neighbour whose newer plans were lost is read where its held plan
  // puts it now, by every row that reads it (the round-0 jamming geometry
  // and the shield too, not only the guard).
  for (int u : neighbours_) plans_[u] = plan_held_to(plans_[u], step_, s_.time.dt, states_[u]);

  // A coupled neighbour without its round r − 1 plan and prices: the pair's
  // split cannot be derived, so its stages are guarded instead, from the
  // neighbour's reach (coupling.h, guard_stage): safe whatever it plans.
  std::set<int> guarded;  // scenario indices
  for (const auto& [key, c] : couplings_)
    if (!in.exact(c.neighbour)) guarded.insert(c.neighbour);
  report.guarded = static_cast<int>(guarded.size());

  // The step's own rows see the plans of its first round only: the jammers'
  // round-0 plans set every radar's effective range and every shield, so
  // the rounds coordinate one fixed problem, the joint reference's.
  if (step_plans_of_ != step_) {
    step_plans_ = plans_;
    step_plans_of_ = step_;
  }
  const double t = step_ * s_.time.dt;
  RoundProblem problem;
  problem.data = model::build_local(model::WorldSnapshot{&s_, t, states_, step_plans_}, self_, neighbours_,
                                    settings_.policy);
  // Coupling rows from the two round r − 1 plans, and the neighbour's price on its side.
  std::map<CouplingKey, std::vector<double>> new_shares;
  for (const auto& [key, c] : couplings_) {
    if (guarded.count(c.neighbour)) new_shares[key] = shares_.at(key);  // kept until the pair hears each other again
    else add_split_rows(key, c, in.exact_prices.at(c.neighbour), problem, new_shares[key]);
  }
  for (int u : guarded) add_guard_rows(u, problem);
  problem.guarded = !guarded.empty();
  problem.split_scale = s_.safety.d_min;
  if (shield_coupled()) couple_shield(problem.data);

  const int shift = step_ - previous_step_;
  const WarmStart warm{previous_.get(), &previous_solution_, shift};
  const bool can_warm = previous_ && (shift == 0 || shift == 1);
  LadderSolve solved = solve_with_fallbacks(solver_, problem, can_warm ? &warm : nullptr, report);
  const std::map<CouplingKey, std::vector<double>> shares_before = shares_, prices_before = prices_;
  if (report.usable && report.fallback >= 2) {
    // What the plan falls short of its split rows: never silent.
    const SplitShortfall missed = split_shortfall(*solved.problem, solved.result.solution.x);
    report.split_shortfall_m = missed.collision_m;
    report.link_shortfall_m = missed.link_m;
  }
  if (report.usable) {
    plans_[self_] = model::plan_of(*solved.problem, solved.result.solution.x, 0, t);
    shares_ = std::move(new_shares);
    const double cap = price_cap(solved.problem->vehicle_objective(solved.result.solution.x, 0));
    read_prices(*solved.problem, solved.result.solution, problem, cap, prices_);
    previous_ = std::move(solved.problem);
    previous_solution_ = solved.result.solution;
    previous_step_ = step_;
  } else {
    previous_.reset();  // the plan of round r − 1 is kept: it met its rows
    report.held = !guarded.empty();
  }
  // The round's residual, against what this UAV published for round r − 1.
  report.residual = round_residual(plan_msg_.positions, plans_[self_].positions, shares_before, shares_, prices_before,
                                   prices_, settings_.residual.price_floor);
  report.settled = report.usable && report.outcome == SolveOutcome::kConverged && report.fallback < 2 &&
                   report.guarded == 0 && report.residual.within(settings_.residual);
  settled_ = report.settled;
  neighbours_settled_ = in.all_settled;
  plan_msg_ = {id_, step_, round, epoch_, plans_[self_].positions};
  plan_msg_.settled = report.settled;
  price_msg_ = make_price_message(round);
  return report;
}

void LocalPlanner::couple_shield(model::FormationProblemData& data) const {
  // As a beneficiary: the shield at the jammer's round r − 1 plan.
  shield_at_plans(data.exposure, plans_, states_, s_.time.dt);
  if (!is_missile_jammer(s_.uavs[self_])) return;
  // As a jammer: the exposure of every UAV it reads, at its round r − 1 plan.
  for (int u : neighbours_) {
    if (!awaited_.count(s_.uavs[u].id)) continue;
    const std::vector<model::ExposureTerm> terms =
        beneficiary_terms(s_, self_, u, step_plans_[u], plans_[u], states_, step_ * s_.time.dt);
    data.exposure.insert(data.exposure.end(), terms.begin(), terms.end());
  }
}

model::Control LocalPlanner::fly() {
  const double dt = s_.time.dt;
  const model::Control c = model::saturate(plans_[self_].controls.front(), states_[self_], s_.limits);
  states_[self_] = model::step(states_[self_], c, dt);
  plans_[self_] = model::shift_plan(plans_[self_], dt);
  for (auto& [key, v] : shares_) shift_stages(v);
  for (auto& [key, v] : prices_) shift_stages(v);
  return c;
}

}  // namespace formation::planning
