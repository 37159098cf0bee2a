#include <spdlog/spdlog.h>
#include "formation/planning/swarm.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <map>
#include <memory>

#include "formation/model/formation_problem.h"
#include "formation/planning/fault_state.h"
#include "formation/planning/memory_exchange.h"
#include "formation/planning/step_runner.h"
#include "formation/planning/telemetry.h"

namespace formation::planning {

namespace {

using Clock = std::chrono::steady_clock;

// The swarm's state between steps: one planner and its step runner per
// UAV by scenario index (null once killed), the faults (radio and
// membership, as the ground station keeps them) and the in-memory network
// every runner sends into.
class Swarm {
 public:
  Swarm(const model::Scenario& s, const SwarmOptions& options)
      : s_(s), options_(options), faults_(s, options.reconfigure) {
    PlannerSettings settings;
    settings.solver = solver_settings_for(s);
    settings.price_weight = options.price_weight;
    for (const auto& uav : s.uavs) {
      Member m;
      m.planner = std::make_unique<LocalPlanner>(s, uav.id, settings);
      m.runner = std::make_unique<StepRunner>(*m.planner, network_.port(uav.id), faults_.radio());
      members_.push_back(std::move(m));
    }
    for (const auto& t : s.threats) was_active_.push_back(t.active_at(0));
    // The agents' hello (step −1), which a receiver keeps like any state.
    for (auto& m : members_)
      network_.port(m.planner->id()).send_state(m.runner->hello(), model::Control{}, std::nullopt);
    network_.deliver();
  }

  // Faults fall due as the ground station applies them: at the first step
  // whose time is not before theirs, in the file's order; a fault that
  // cannot apply is refused with the reason, as the ground station does.
  void apply_faults(int step, SwarmLog* log) {
    const double t = step * s_.time.dt;
    for (size_t f = 0; f < s_.faults.size(); ++f) {
      const model::Fault& fault = s_.faults[f];
      if (applied_.count(f) || fault.at > t + 1e-9) continue;
      applied_.insert(f);
      const std::string refusal = faults_.apply(fault);
      if (refusal.empty() && fault.kind == "kill_uav") retire(s_.uav_index(fault.uavs[0]));
      if (log) log->events.push_back({t, step, "scenario", describe(fault), refusal.empty() ? "applied" : "refused: " + refusal});
    }
    if (auto a = faults_.take_new_assignment()) {
      for (auto& m : members_)
        if (m.planner) m.planner->set_assignment(*a);
      if (log) {
        ++log->reconfigurations;
        log->events.push_back({t, step, "reconfiguration", "epoch " + std::to_string(a->epoch), describe(*a)});
      }
    }
  }

  // The agents restart their solves cold whenever the ground station
  // publishes a new threat-map revision: at step 0 and whenever a threat's
  // window opens or closes.
  void refresh_threats(int step) {
    const double t = step * s_.time.dt;
    bool changed = step == 0;
    for (size_t i = 0; i < s_.threats.size(); ++i) {
      const bool active = s_.threats[i].active_at(t);
      changed = changed || active != was_active_[i];
      was_active_[i] = active;
    }
    if (!changed || s_.threats.empty()) return;
    for (auto& m : members_)
      if (m.planner) m.planner->set_threats(s_.threats);
  }

  // Starts `step` on every live UAV's runner.
  void start(int step, int rounds, bool send_last) {
    for (StepRunner* r : live()) r->start(step, rounds, send_last);
  }
  // One phase of the step on every live UAV, then delivery. The runners
  // of a phase are independent (each reads only what was delivered before
  // it): they run on options_.threads threads, and the outcome does not
  // depend on how many. False once the step is done.
  bool advance() {
    const std::vector<StepRunner*> runners = live();
    std::vector<char> more(runners.size(), 0);
    const auto one = [&](size_t i) { more[i] = runners[i]->advance(); };
    const int threads = std::max(1, std::min<int>(options_.threads, static_cast<int>(runners.size())));
    if (threads == 1) {
      for (size_t i = 0; i < runners.size(); ++i) one(i);
    } else {
      std::atomic<size_t> next{0};
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&] {
          for (size_t i = next++; i < runners.size(); i = next++) one(i);
        });
      for (auto& t : pool) t.join();
    }
    network_.deliver();
    return std::any_of(more.begin(), more.end(), [](char m) { return m != 0; });
  }

  // What each live UAV's step did, logged as the ground station logs it.
  void log_step(int step, SwarmLog& log) const {
    const double t = step * s_.time.dt;
    const long long live_others = static_cast<long long>(live().size()) - 1;
    for (const auto& m : members_) {
      if (!m.runner) continue;
      const StepReport& rep = m.runner->report();
      const LocalPlanner& p = *m.planner;
      log.deliveries += static_cast<long long>(options_.rounds) * rep.recipients;
      log.broadcast_deliveries += static_cast<long long>(options_.rounds) * live_others;
      for (const auto& [id, d] : rep.heard) log.links.push_back({t, p.id(), id, d});
      log.other_epoch += rep.heard_other_epoch;
      // The ground station's solver figures: the last round's solve per agent-step.
      if (!rep.rounds.empty()) {
        const RoundReport& last = rep.rounds.back();
        count_solve(log.solver, last.solve_ms, last.solved ? last.outcome : SolveOutcome::kConverged);
      }
      log.step_solve_ms.push_back(rep.solve_ms());
      model::TrajectoryRow row;
      row.t = t;
      row.id = p.id();
      row.p = rep.before.position();
      row.psi = rep.before.pose[3];
      row.role = s_.uavs[p.index()].role;
      row.alive = rep.before.alive;
      record_assignment(p.scenario().uavs[p.index()], p.epoch(), row);
      row.v = rep.applied.v;
      row.omega = rep.applied.omega;
      row.vz = rep.applied.vz;
      log.trajectory.push_back(row);
    }
  }

  // The mission's planning figures: every UAV's, killed ones included.
  Telemetry telemetry() const {
    std::vector<Telemetry> all = retired_;
    for (const auto& m : members_)
      if (m.runner) all.push_back(m.runner->telemetry());
    Telemetry sum;
    for (const Telemetry& t : all) {
      sum.stale += t.stale;
      sum.holds += t.holds;
      sum.guarded += t.guarded;
      sum.one_sided += t.one_sided;
      sum.refused += t.refused;
      sum.rounds_solved += t.rounds_solved;
      sum.link_fallbacks += t.link_fallbacks;
      sum.elastic_fallbacks += t.elastic_fallbacks;
      sum.split_shortfalls += t.split_shortfalls;
      sum.link_shortfalls += t.link_shortfalls;
      sum.max_split_shortfall_m = std::max(sum.max_split_shortfall_m, t.max_split_shortfall_m);
      sum.max_link_shortfall_m = std::max(sum.max_link_shortfall_m, t.max_link_shortfall_m);
    }
    return sum;
  }

  int alive() const { return static_cast<int>(live().size()); }
  // Of the live UAVs, those whose last round planned kept its previous plan.
  int holds_in_last_round() const {
    int holds = 0;
    for (const StepRunner* r : live()) holds += !r->report().rounds.empty() && r->report().rounds.back().held;
    return holds;
  }
  std::vector<const LocalPlanner*> planners() const {
    std::vector<const LocalPlanner*> out;
    for (const auto& m : members_)
      if (m.planner) out.push_back(m.planner.get());
    return out;
  }

 private:
  struct Member {
    std::unique_ptr<LocalPlanner> planner;
    std::unique_ptr<StepRunner> runner;
  };
  std::vector<StepRunner*> live() const {
    std::vector<StepRunner*> out;
    for (const auto& m : members_)
      if (m.runner) out.push_back(m.runner.get());
    return out;
  }
  void retire(int index) {
    Member& m = members_[index];
    if (!m.runner) return;
    retired_.push_back(m.runner->telemetry());
    m.runner.reset();
    m.planner.reset();
  }

  const model::Scenario& s_;
  SwarmOptions options_;
  FaultState faults_;
  MemoryNetwork network_;
  std::vector<Member> members_;
  std::vector<Telemetry> retired_;
  std::set<size_t> applied_;
  std::vector<bool> was_active_;
};

int steps_of(const model::Scenario& s, int max_steps) {
  return max_steps >= 0 ? std::min(max_steps, s.time.steps()) : s.time.steps();
}

}  // namespace

SwarmLog run_swarm_mission(const model::Scenario& s, const SwarmOptions& options) {
  const auto start = Clock::now();
  SwarmLog log;
  Swarm swarm(s, options);
  const int steps = steps_of(s, options.max_steps);
  for (int step = 0; step < steps; ++step) {
    swarm.apply_faults(step, &log);
    if (swarm.alive() == 0) break;
    if (options.progress) options.progress(step, swarm.alive());
    swarm.refresh_threats(step);
    swarm.start(step, options.rounds, false);
    while (swarm.advance()) {
    }
    swarm.log_step(step, log);
    if (options.verbose) spdlog::debug("step {}: {} UAVs, holds so far {}", step, swarm.alive(), swarm.telemetry().holds);
  }
  const Telemetry t = swarm.telemetry();
  log.holds = static_cast<long long>(t.holds);
  log.guarded = static_cast<long long>(t.guarded);
  log.stale = static_cast<long long>(t.stale);
  log.refused = static_cast<long long>(t.refused);
  log.one_sided = static_cast<long long>(t.one_sided);
  log.rounds_solved = static_cast<long long>(t.rounds_solved);
  log.link_fallbacks = static_cast<long long>(t.link_fallbacks);
  log.elastic_fallbacks = static_cast<long long>(t.elastic_fallbacks);
  log.split_shortfalls = static_cast<long long>(t.split_shortfalls);
  log.link_shortfalls = static_cast<long long>(t.link_shortfalls);
  log.max_split_shortfall_m = t.max_split_shortfall_m;
  log.max_link_shortfall_m = t.max_link_shortfall_m;
  log.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return log;
}

OpenLoopStudy study_rounds(const model::Scenario& s, int step, int rounds, const SwarmOptions& options) {
  OpenLoopStudy study;
  study.step = step;
  Swarm swarm(s, options);
  for (int k = 0; k < step; ++k) {
    swarm.apply_faults(k, nullptr);
    swarm.refresh_threats(k);
    swarm.start(k, options.rounds, false);
    while (swarm.advance()) {
    }
  }
  swarm.apply_faults(step, nullptr);
  swarm.refresh_threats(step);
  // The snapshot: every live UAV's state and round-0 (shifted) plan.
  model::WorldSnapshot world;
  world.scenario = &s;
  world.t = step * s.time.dt;
  for (const auto& uav : s.uavs) {
    world.states.push_back(model::initial_state(uav));
    world.states.back().alive = false;
    world.plans.emplace_back();
  }
  for (const LocalPlanner* p : swarm.planners()) {
    world.states[p->index()] = p->state();
    world.plans[p->index()] = p->plan();
  }
  // Round 0 and the radio; every round after it goes out, to be judged.
  swarm.start(step, rounds, true);
  swarm.advance();
  swarm.advance();
  // The joint problem of the snapshot, solved twice: cold, and from the
  // planners' own starting point (each one's previous-step solution,
  // shifted, as its first round starts); the better answer is the
  // reference, so a bad cold start of the nonconvex joint problem does not
  // flatter the rounds.
  model::FormationProblem joint(model::build_centralized(world, model::Policy::kFormation));
  std::map<int, int> joint_vehicle;  // UAV id → vehicle of the joint problem
  for (int i = 0; i < joint.num_vehicles(); ++i) joint_vehicle[joint.data().vehicles[i].id] = i;
  solver::InteriorPointSolver solver(solver_settings_for(s));
  Eigen::VectorXd start(joint.dimensions().num_variables);
  joint.initial_point(start);
  for (const LocalPlanner* p : swarm.planners()) {
    if (!p->last_problem()) continue;
    const solver::PrimalDualPoint mapped =
        model::map_warm_start(*p->last_problem(), p->last_solution(), joint, 1);
    const int i = joint_vehicle.at(p->id());
    for (int k = 0; k < joint.horizon(); ++k)
      start.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i)) =
          mapped.x.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i));
  }
  solver::PrimalDualPoint warm = model::primal_warm_start(joint, start);
  solver::SolverResult joint_result = solver.solve(joint, nullptr);
  const solver::SolverResult from_plans = solver.solve(joint, &warm);
  const auto judged = [&](const solver::SolverResult& r) {
    // Both answers are judged alike: the formation's cost with the exact ℓ1
    // penalty of the elastic rows (an interior point carries e slightly above it).
    Eigen::VectorXd x = r.solution.x;
    joint.fit_elastic(x, 0.0);
    double f = 0;
    joint.objective(x, f);
    return plan_usable(r) ? f : std::numeric_limits<double>::infinity();
  };
  if (judged(from_plans) < judged(joint_result)) joint_result = from_plans;
  study.joint_converged = solver::succeeded(joint_result.status);
  study.joint_objective = judged(joint_result);

  const auto& rows = joint.data().rows;
  Eigen::VectorXd g(joint.dimensions().num_inequalities);
  joint.inequalities(joint_result.solution.x, g);
  // How far a pair row is from its bound at x, in metres (> 0: violated).
  const auto pair_excess = [&](const Eigen::VectorXd& x, const model::InequalityRow& row) {
    const double d = (joint.position(x, row.stage, row.vehicle) - joint.position(x, row.stage, row.other)).norm();
    return row.kind == model::RowKind::kPairCollision ? row.bound - d : d - row.bound;
  };
  for (const auto& row : rows) {
    if (row.kind == model::RowKind::kPairCollision) {
      ++study.collision_rows;
      study.binding_collision += pair_excess(joint_result.solution.x, row) > -1.0;
    } else if (row.kind == model::RowKind::kPairLink) {
      ++study.link_rows;
      study.binding_link += pair_excess(joint_result.solution.x, row) > -1.0;
    }
  }

  for (int r = 1; r <= rounds; ++r) {
    swarm.advance();
    OpenLoopRound out;
    out.round = r;
    out.holds = swarm.holds_in_last_round();
    // The joint plan the rounds reached, from each planner's last solution.
    Eigen::VectorXd x = joint_result.solution.x;
    for (const LocalPlanner* p : swarm.planners()) {
      if (!p->last_problem()) continue;
      const model::FormationProblem& local = *p->last_problem();
      const int i = joint_vehicle.at(p->id());
      for (int k = 0; k < joint.horizon(); ++k)
        x.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i)) =
            p->last_solution().x.segment<model::FormationProblem::kVarsPerStage>(local.var(k, 0));
    }
    joint.fit_elastic(x, 0.0);
    joint.objective(x, out.objective);
    out.gap = (out.objective - study.joint_objective) / std::max(1e-12, std::abs(study.joint_objective));
    for (const auto& row : rows)
      if (row.kind == model::RowKind::kPairCollision || row.kind == model::RowKind::kPairLink)
        out.max_violation_m = std::max(out.max_violation_m, pair_excess(x, row));
    study.rounds.push_back(out);
  }
  return study;
}

}  // namespace formation::planning
