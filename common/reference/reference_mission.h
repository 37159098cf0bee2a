#pragma once
// The centralized reference: one process, no DDS, the whole formation
// solved jointly (exact coupling) over a receding horizon for the whole
// mission. The distributed agents are measured against it.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formation/model/formation_problem.h"
#include "formation/model/metrics.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/mission/fault_state.h"
#include "formation/solver/result.h"
#include "formation/solver/settings.h"

namespace formation::reference {

struct MissionOptions {
  model::Policy policy = model::Policy::kFormation;
  int max_steps = -1;      // < 0: the scenario's duration
  bool verbose = false;    // one line per step on the log (debug level)
  // Called before each step with the steps flown so far and the UAVs alive.
  std::function<void(int done, int alive)> progress;
  // The scenario's faults are applied as the ground station applies them
  // (mission/fault_state.h): a killed UAV leaves, a cut link is no
  // backbone edge, and the formation reconfigures (false: the ablation).
  // Message loss has no meaning for a joint solve and is ignored.
  bool reconfigure = true;
};

struct MissionLog {
  std::vector<model::TrajectoryRow> trajectory;
  std::vector<mission::MissionEvent> events;
  // One entry per step: a step whose joint solve failed and whose link
  // fallback solved counts as that solve (its time is both attempts').
  model::SolverStats solver;
  int link_fallbacks = 0;  // steps flown on the link fallback's plan (events.csv says which)
  double wall_s = 0;
};

MissionLog run_reference_mission(const model::Scenario& scenario, const MissionOptions& options);

// The link fallback's problem (docs/model.md, "The joint reference"): the
// same rows, every backbone link elastic; null when there is no link row.
std::unique_ptr<model::FormationProblem> with_elastic_links(const model::FormationProblem& problem);
// How far the plan x stretches its longest backbone link beyond the
// distance its row allows [m] (0: every link met).
double longest_link_shortfall(const model::FormationProblem& problem, const Eigen::VectorXd& x);

}  // namespace formation::reference
