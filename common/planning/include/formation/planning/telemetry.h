#pragma once
// One UAV's planning figures over a mission, kept where they are made (the
// step runner) and read by whoever reports them: the in-process swarm sums
// its planners' records; an agent carries its record in every report sample
// (idl/formation.idl, PlanningTelemetry; dds/conversions.h) and the ground
// station sums the agents' records. Both write the sum with to_json(), so
// results.json names a figure the same way whichever transport flew it.
// A new figure is a field here, a line in for_each_figure(), its count in
// add(), and its field in the IDL with the two lines that convert it.

#include <nlohmann/json.hpp>

#include "formation/planning/round_report.h"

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
  // The exchange rounds planned in the last step (0..kMaxRounds).
  int last_rounds = 0;

  void add(const RoundReport& round, double plan_s);
  // Another UAV's figures into these (the formation's totals): counts add
  // up, maxima are taken; the last round's fields are left alone.
  void merge(const Telemetry& other);
};

// How two UAVs' values of a figure combine into the formation's.
enum class Combine { kSum, kMax };

// Every cumulative figure with its name in results.json, as a pointer to
// its member: f(name, &Telemetry::field, combine). The last round's fields
// are not figures of a mission and are left out.
template <class F>
void for_each_figure(F&& f) {
  f("state_misses", &Telemetry::state_misses, Combine::kSum);
  f("stale_inputs", &Telemetry::stale, Combine::kSum);
  f("holds", &Telemetry::holds, Combine::kSum);
  f("guarded_pairs", &Telemetry::guarded, Combine::kSum);
  f("one_sided_couplings", &Telemetry::one_sided, Combine::kSum);
  f("refused_inputs", &Telemetry::refused, Combine::kSum);
  f("local_solves", &Telemetry::rounds_solved, Combine::kSum);
  f("link_fallbacks", &Telemetry::link_fallbacks, Combine::kSum);
  f("elastic_fallbacks", &Telemetry::elastic_fallbacks, Combine::kSum);
  f("split_shortfalls", &Telemetry::split_shortfalls, Combine::kSum);
  f("link_shortfalls", &Telemetry::link_shortfalls, Combine::kSum);
  f("max_split_shortfall_m", &Telemetry::max_split_shortfall_m, Combine::kMax);
  f("max_link_shortfall_m", &Telemetry::max_link_shortfall_m, Combine::kMax);
  f("plan_s", &Telemetry::plan_s, Combine::kSum);
}

// The figures by name (results.json's "planning" block of an agents' run,
// and the in-process swarm's "swarm" block).
nlohmann::json to_json(const Telemetry& t);

// A split row missed by more than this [m] counts as a shortfall.
inline constexpr double kShortfallTolerance_m = 1e-3;

}  // namespace formation::planning
