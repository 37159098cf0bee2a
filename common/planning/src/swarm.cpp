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
#include "formation/planning/history.h"

namespace formation::planning {

namespace {

using Clock = std::chrono::steady_clock;


// What a receiver keeps of one sender (history.h), as the agents' mailbox does.
struct Heard {
  History<StateMessage> states;
  History<PlanMessage> plans;
  History<PriceMessage> prices;
};

// The swarm's state between steps: planners by scenario index (null once
// killed), the faults (radio and membership, as the ground station keeps
// them) and what every sender has published, for the last few steps.
class Swarm {
 public:
  Swarm(const model::Scenario& s, const SwarmOptions& options)
      : s_(s), options_(options), faults_(s, options.reconfigure) {
    PlannerSettings settings;
    settings.solver = solver_settings_for(s);
    settings.price_weight = options.price_weight;
    for (const auto& uav : s.uavs) planners_.push_back(std::make_unique<LocalPlanner>(s, uav.id, settings));
    for (const auto& t : s.threats) was_active_.push_back(t.active_at(0));
    // The agents' hello (step −1), which a receiver keeps like any state.
    for (auto& p : planners_) {
      StateMessage hello;
      hello.id = p->id();
      hello.step = -1;
      hello.position = p->state().position();
      hello.heading = p->state().pose[3];
      hello.speed = p->state().speed;
      heard_[p->id()].states.put(hello);
    }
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
      if (refusal.empty() && fault.kind == "kill_uav") planners_[s_.uav_index(fault.uavs[0])].reset();
      if (log) log->events.push_back({t, step, "scenario", describe(fault), refusal.empty() ? "applied" : "refused: " + refusal});
    }
    if (auto a = faults_.take_new_assignment()) {
      for (auto& p : planners_)
        if (p) p->set_assignment(*a);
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
    for (auto& p : planners_)
      if (p) p->set_threats(s_.threats);
  }

  // Round 0 and the radio: everyone publishes; each hears the newest state
  // of every other at or before round 0 that its radio did not lose.
  void open_step(int step, SwarmLog* log) {
    step_ = step;
    for (auto& p : planners_) {
      if (!p) continue;
      auto r0 = p->open_step(step);
      Heard& h = heard_[p->id()];
      h.states.put(r0.state);
      h.plans.put(r0.plan);
      h.prices.put(r0.prices);
    }
    const Radio& radio = faults_.radio();
    for (auto& p : planners_) {
      if (!p) continue;
      std::map<int, StateMessage> others;
      for (const auto& [sender, h] : heard_) {
        const int id = sender;  // (a structured binding cannot be captured by clang 14)
        if (id == p->id()) continue;
        const StateMessage* st = h.states.at_or_before(
            Stamp::of(step, 0), [&](Stamp at) { return !radio.drops(p->id(), id, Channel::kState, at.step, at.round); });
        if (st) others[id] = *st;
      }
      p->begin_step(others, radio);
      if (log) {
        const long long live_others = std::count_if(planners_.begin(), planners_.end(), [](const auto& q) { return q != nullptr; }) - 1;
        log->deliveries += static_cast<long long>(options_.rounds) * static_cast<long long>(p->recipients().size());
        log->broadcast_deliveries += static_cast<long long>(options_.rounds) * live_others;
        for (const auto& [id, d] : p->heard()) log->links.push_back({step * s_.time.dt, p->id(), id, d});
        log->other_epoch += p->heard_other_epoch();
      }
    }
  }

  // One exchange round: every planner reads its neighbours' previous round
  // (or, lost, their newest older data), then all publish together (Jacobi).
  // `publish`: the agents publish every round but a step's last (nobody
  // reads it); the open-loop study publishes every round it runs.
  void round(int r, bool publish, SwarmLog* log, std::vector<double>* solve_ms, std::vector<RoundReport>* last) {
    // The planners of a round are independent (each reads the exchange,
    // which nobody writes until all have planned): they run on
    // options_.threads threads, and the outcome does not depend on how many.
    std::vector<LocalPlanner*> live;
    for (auto& p : planners_)
      if (p) live.push_back(p.get());
    std::vector<RoundReport> reports(live.size());
    const Radio& radio = faults_.radio();
    const Stamp want = Stamp::of(step_, r - 1);
    const auto plan = [&](size_t i) {
      const int self = live[i]->id();
      std::map<int, NeighbourRound> heard;
      for (const auto& entry : live[i]->heard()) {
        const int id = entry.first;  // (a structured binding cannot be captured by clang 14)
        const Heard& h = heard_.at(id);
        NeighbourRound& n = heard[id];
        const auto kept = [&](Channel channel) {
          return [&, channel](Stamp at) { return !radio.drops(self, id, channel, at.step, at.round); };
        };
        n.plan = h.plans.at_or_before(want, kept(Channel::kPlan));
        n.prices = h.prices.at_or_before(want, kept(Channel::kPrices));
      }
      reports[i] = live[i]->plan_round(r, heard);
    };
    const int threads = std::max(1, std::min<int>(options_.threads, static_cast<int>(live.size())));
    if (threads == 1) {
      for (size_t i = 0; i < live.size(); ++i) plan(i);
    } else {
      std::atomic<size_t> next{0};
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&] {
          for (size_t i = next++; i < live.size(); i = next++) plan(i);
        });
      for (auto& t : pool) t.join();
    }
    if (last) last->clear();
    for (size_t i = 0; i < live.size(); ++i) {
      const RoundReport& rep = reports[i];
      if (log) {
        log->holds += rep.held;
        log->guarded += rep.guarded;
        log->stale += rep.stale;
        log->refused += rep.refused;
        log->one_sided += rep.one_sided;
        log->rounds_solved += rep.solved;
        log->link_fallbacks += rep.solved && rep.usable && rep.fallback == 2;
        log->elastic_fallbacks += rep.solved && rep.usable && rep.fallback == 3;
        if (rep.split_shortfall_m > 1e-3) ++log->split_shortfalls;
        log->max_split_shortfall_m = std::max(log->max_split_shortfall_m, rep.split_shortfall_m);
        if (rep.link_shortfall_m > 1e-3) ++log->link_shortfalls;
        log->max_link_shortfall_m = std::max(log->max_link_shortfall_m, rep.link_shortfall_m);
      }
      if (solve_ms) (*solve_ms)[live[i]->index()] += rep.solve_ms;
      if (last) last->push_back(rep);
    }
    // Published together once everyone has read: the exchange holds round r
    // now. The agents publish every round but the last (nobody reads it).
    if (publish)
      for (LocalPlanner* p : live) {
        heard_[p->id()].plans.put(p->plan_message());
        heard_[p->id()].prices.put(p->price_message());
      }
  }

  // Flies every live UAV and logs what was flown, as the ground station does.
  void fly(int step, SwarmLog& log) {
    for (auto& p : planners_) {
      if (!p) continue;
      model::TrajectoryRow row;
      const model::VehicleState before = p->state();
      row.t = step * s_.time.dt;
      row.id = p->id();
      row.p = before.position();
      row.psi = before.pose[3];
      row.role = s_.uavs[p->index()].role;
      row.alive = before.alive;
      record_assignment(p->scenario().uavs[p->index()], p->epoch(), row);
      const model::Control c = p->fly();
      row.v = c.v;
      row.omega = c.omega;
      row.vz = c.vz;
      log.trajectory.push_back(row);
      // The report after the step (round −1), which receivers keep as a state.
      StateMessage report;
      report.id = p->id();
      report.step = step;
      report.round = -1;
      report.epoch = p->epoch();
      report.position = before.position();
      report.heading = before.pose[3];
      report.speed = c.v;
      report.alive = before.alive;
      heard_[p->id()].states.put(report);
    }
  }

  bool any_alive() const {
    for (const auto& p : planners_)
      if (p) return true;
    return false;
  }
  std::vector<std::unique_ptr<LocalPlanner>>& planners() { return planners_; }

 private:
  const model::Scenario& s_;
  SwarmOptions options_;
  FaultState faults_;
  std::vector<std::unique_ptr<LocalPlanner>> planners_;
  std::set<size_t> applied_;
  std::vector<bool> was_active_;
  std::map<int, Heard> heard_;  // by sender id
  int step_ = 0;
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
  std::vector<RoundReport> last;
  for (int step = 0; step < steps; ++step) {
    swarm.apply_faults(step, &log);
    if (!swarm.any_alive()) break;
    if (options.progress) {
      int alive = 0;
      for (const auto& p : swarm.planners()) alive += p != nullptr;
      options.progress(step, alive);
    }
    swarm.refresh_threats(step);
    swarm.open_step(step, &log);
    std::vector<double> solve_ms(s.uavs.size(), 0.0);
    for (int r = 1; r <= options.rounds; ++r) swarm.round(r, r < options.rounds, &log, &solve_ms, &last);
    // The ground station's solver figures: the last round's solve per agent-step.
    for (const RoundReport& rep : last) {
      log.solver.solve_ms.push_back(rep.solve_ms);
      if (rep.solved && rep.outcome == SolveOutcome::kStoppedShort) ++log.solver.max_iter_hits;
      if (rep.solved && rep.outcome == SolveOutcome::kFailed) ++log.solver.failures;
    }
    int live = 0;
    for (const auto& p : swarm.planners())
      if (p) log.step_solve_ms.push_back(solve_ms[p->index()]), ++live;
    if (options.verbose) spdlog::debug("step {}: {} UAVs, holds so far {}", step, live, log.holds);
    swarm.fly(step, log);
  }
  log.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return log;
}

OpenLoopStudy study_rounds(const model::Scenario& s, int step, int rounds, const SwarmOptions& options) {
  OpenLoopStudy study;
  study.step = step;
  Swarm swarm(s, options);
  SwarmLog log;
  for (int k = 0; k < step; ++k) {
    swarm.apply_faults(k, nullptr);
    swarm.refresh_threats(k);
    swarm.open_step(k, nullptr);
    for (int r = 1; r <= options.rounds; ++r) swarm.round(r, r < options.rounds, nullptr, nullptr, nullptr);
    swarm.fly(k, log);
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
  for (const auto& p : swarm.planners()) {
    if (!p) continue;
    world.states[p->index()] = p->state();
    world.plans[p->index()] = p->plan();
  }
  swarm.open_step(step, nullptr);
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
  for (const auto& p : swarm.planners()) {
    if (!p || !p->last_problem()) continue;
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

  std::vector<RoundReport> last;
  for (int r = 1; r <= rounds; ++r) {
    swarm.round(r, true, nullptr, nullptr, &last);
    OpenLoopRound out;
    out.round = r;
    for (const auto& rep : last) out.holds += rep.held;
    // The joint plan the rounds reached, from each planner's last solution.
    Eigen::VectorXd x = joint_result.solution.x;
    for (const auto& p : swarm.planners()) {
      if (!p || !p->last_problem()) continue;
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
