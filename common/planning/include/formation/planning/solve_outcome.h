#pragma once
// The one meaning of a solve's outcome, for the reference, the agents (the
// wire's UavState::solver_status is this enum's value), the ground station
// and the swarm, and the one place results.json's solver figures are
// counted: solver.max_iter_hits counts kStoppedShort (an iteration or time
// limit or a stall, the plan flown all the same), solver.failures counts
// kFailed (the plan not flown).

#include <optional>

#include "formation/model/metrics.h"
#include "formation/solver/result.h"

namespace formation::planning {

enum class SolveOutcome : int { kConverged = 0, kStoppedShort = 1, kFailed = 2 };

// A plan is flown if the solve converged, or stopped (iteration or time
// limit, stalled line search) with the dynamics and constraints nearly met.
bool plan_usable(const solver::SolverResult& result);
SolveOutcome outcome_of(const solver::SolverResult& result);
// The outcome a wire value names; none for a value no agent sends.
std::optional<SolveOutcome> solve_outcome_from_wire(int value);

// One solve into the mission's solver figures.
void count_solve(model::SolverStats& stats, double solve_ms, SolveOutcome outcome);

}  // namespace formation::planning
