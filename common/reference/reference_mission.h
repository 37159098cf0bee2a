#pragma once
// The centralized reference: one process, no DDS, the whole formation
// solved jointly (exact coupling) over a receding horizon for the whole
// mission. The distributed agents are measured against it.

#include <string>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/solver/result.h"
#include "formation/solver/settings.h"

namespace formation::reference {

struct MissionOptions {
  model::Policy policy = model::Policy::kFormation;
  int max_steps = -1;      // < 0: the scenario's duration
  bool verbose = false;    // one line per step on stderr
};

struct MissionLog {
  std::vector<model::TrajectoryRow> trajectory;
  model::SolverStats solver;
  double wall_s = 0;
};

// The solver settings a scenario asks for: the paper preset with the
// scenario's C and ξ.
solver::SolverSettings solver_settings_for(const model::Scenario& scenario);

// A plan is flown if the solve converged, or stopped (iteration or time
// limit, stalled line search) with the dynamics and constraints nearly
// satisfied: the feasible mode keeps inequalities satisfied, so such a plan
// is safe if not optimal. Shared by the reference and the agents.
bool plan_usable(const solver::SolverResult& result);

MissionLog run_reference_mission(const model::Scenario& scenario, const MissionOptions& options);

}  // namespace formation::reference
