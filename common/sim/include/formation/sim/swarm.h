#pragma once
// The in-process swarm: N local planners in one process, exchanging the
// same messages through an in-memory exchange with the DDS agents' round
// protocol and radio (range, cut links, killed UAVs). In lockstep the DDS
// run and this one feed every planner the same bits, so they write the same
// trajectory.csv (tested); this one needs no processes, so the method can be
// studied at 100+ UAVs and round by round.

#include <algorithm>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/mission/fault_state.h"
#include "formation/planning/round_residual.h"
#include "formation/planning/telemetry.h"

namespace formation::sim {

struct SwarmOptions {
  int rounds = 3;         // exchange rounds per control step (the cap, when until_settled)
  // Rounds that stop on a residual (planning/round_residual.h): at least
  // min_rounds, at most `rounds`; false: exactly `rounds`.
  bool until_settled = false;
  int min_rounds = 1;
  planning::ResidualTolerance residual;
  planning::RoundLimits round_limits() const {
    return until_settled ? planning::RoundLimits::settling(min_rounds, rounds) : planning::RoundLimits::fixed(rounds);
  }
  int max_steps = -1;     // < 0: the scenario's duration
  double price_weight = 0.5;  // planning::PlannerSettings::price_weight
  bool verbose = false;   // one line per step on the log (debug level)
  // Called before each step with the steps flown so far and the UAVs alive.
  std::function<void(int done, int alive)> progress;
  // Reconfigure the formation when a UAV leaves (assignment.h); false is
  // the ablation: survivors keep their slots and targets.
  bool reconfigure = true;
  // Planners of a round run on this many threads; the flown trajectory is
  // the same for any number (each planner's work is its own).
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

struct LinkUse {
  double t = 0;
  int id = 0, neighbour = 0;
  double distance = 0;
};

struct SwarmLog {
  std::vector<model::TrajectoryRow> trajectory;
  std::vector<mission::MissionEvent> events;  // faults applied or refused, reconfigurations
  int reconfigurations = 0;
  long long other_epoch = 0;   // neighbour states heard with another epoch than the receiver's
  model::SolverStats solver;        // the last round's solve of every agent-step (as the ground station counts)
  std::vector<double> step_solve_ms; // all rounds' solves of every agent-step
  std::vector<LinkUse> links;        // whose data each UAV used at each step
  // Every planner's figures summed (killed UAVs' included): holds, guarded
  // pairs, fallbacks, split and link shortfalls (planning/telemetry.h).
  planning::Telemetry planning;
  // Round samples (a plan and its prices) delivered under neighbour-only
  // delivery (LocalPlanner::recipients), and what broadcasting them to every
  // live UAV would have delivered: each sender's R publications of a step
  // (round 0 and rounds 1..R − 1).
  long long deliveries = 0, broadcast_deliveries = 0;
  double wall_s = 0;
};

SwarmLog run_swarm_mission(const model::Scenario& scenario, const SwarmOptions& options);

}  // namespace formation::sim
