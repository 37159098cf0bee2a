#pragma once
// The swarm's engine, shared by the closed-loop mission (swarm.cpp) and the
// open-loop round study (round_study.cpp): one planner and step runner per
// UAV, the faults as the ground station applies them, and the in-memory
// network every runner sends into.

#include <algorithm>
#include <atomic>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/mission/fault_state.h"
#include "formation/planning/local_planner.h"
#include "formation/planning/step_runner.h"
#include "formation/planning/telemetry.h"
#include "formation/sim/memory_exchange.h"
#include "formation/sim/swarm.h"

namespace formation::sim {

using mission::describe;
using mission::FaultState;
using planning::LocalPlanner;
using planning::PlannerSettings;
using mission::record_assignment;
using planning::RoundReport;
using planning::SolveOutcome;
using planning::solver_settings_for;
using planning::count_solve;
using planning::StepReport;
using planning::StepRunner;
using planning::Telemetry;

// The swarm's state between steps: one planner and its step runner per
// UAV by scenario index (null once killed), the faults (radio and
// membership, as the ground station keeps them) and the in-memory network
// every runner sends into.
class Swarm {
 public:
  Swarm(const model::Scenario& s, const SwarmOptions& options)
      : s_(s), options_(options), faults_(s, options.reconfigure), network_(planning::state_steps(s.time.horizon)) {
    PlannerSettings settings;
    settings.solver = solver_settings_for(s);
    settings.price_weight = options.price_weight;
    settings.residual = options.residual;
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
  void start(int step, planning::RoundLimits limits, bool send_last) {
    for (StepRunner* r : live()) r->start(step, limits, send_last);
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
      log.deliveries += static_cast<long long>(rep.rounds_sent) * rep.recipients;
      log.broadcast_deliveries += static_cast<long long>(rep.rounds_sent) * live_others;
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
      row.rounds = static_cast<int>(rep.rounds.size());
      log.trajectory.push_back(row);
    }
  }

  // The mission's planning figures: every UAV's, killed ones included.
  Telemetry telemetry() const {
    std::vector<Telemetry> all = retired_;
    for (const auto& m : members_)
      if (m.runner) all.push_back(m.runner->telemetry());
    Telemetry sum;
    for (const Telemetry& t : all) sum.merge(t);
    return sum;
  }

  int alive() const { return static_cast<int>(live().size()); }
  // Of the live UAVs, those that planned round `round` (1..) of this step,
  // and of them those that kept their previous plan there.
  int planned_round(int round) const {
    int n = 0;
    for (const StepRunner* r : live()) n += static_cast<int>(r->report().rounds.size()) >= round;
    return n;
  }
  int holds_in_round(int round) const {
    int holds = 0;
    for (const StepRunner* r : live()) {
      const auto& rounds = r->report().rounds;
      holds += static_cast<int>(rounds.size()) >= round && rounds[static_cast<size_t>(round) - 1].held;
    }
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

}  // namespace formation::sim
