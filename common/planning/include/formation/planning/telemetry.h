#pragma once
// One UAV's planning figures over a mission, kept where they are made (the
// step runner) and read by whoever reports them: the agent's report sample
// (the ground station sums them into results.json) and the in-process
// swarm's log. A new figure is added here, counted in add(), and, to reach
// the ground station, carried by the report sample (idl/formation.idl).

#include "formation/planning/local_planner.h"

namespace formation::planning {

struct Telemetry {
  // Neighbour samples used late: a heard state older than the step's round
  // 0, and, per round, a neighbour without its previous round's plan or
  // prices (RoundReport::stale).
  unsigned long long state_misses = 0, stale = 0;
  unsigned long long misses() const { return state_misses + stale; }
  unsigned long long holds = 0;       // rounds that kept the previous plan (RoundReport::held)
  unsigned long long guarded = 0;     // neighbour-rounds guarded for missing data
  unsigned long long one_sided = 0;   // coupling entries only the sender held
  unsigned long long refused = 0;     // inputs the planner refused as inconsistent
  unsigned long long rounds_solved = 0;
  // Rounds flown on a plan solved with the link rows elastic (fallback 2),
  // or with the collision rows elastic too (fallback 3).
  unsigned long long link_fallbacks = 0, elastic_fallbacks = 0;
  // Rounds whose plan missed a collision (link) split row, and by how much at most [m].
  unsigned long long split_shortfalls = 0, link_shortfalls = 0;
  double max_split_shortfall_m = 0, max_link_shortfall_m = 0;
  double plan_s = 0;  // wall time in the planner's rounds [s]
  // The last round planned: its solve time and outcome (0 when it did not solve).
  double last_solve_ms = 0;
  int last_status = 0;

  void add(const RoundReport& round, double plan_s);
  // Another UAV's figures into these (the formation's totals): counts add
  // up, maxima are taken; the last round's fields are left alone.
  void merge(const Telemetry& other);
};

// A split row missed by more than this [m] counts as a shortfall.
inline constexpr double kShortfallTolerance_m = 1e-3;

}  // namespace formation::planning
