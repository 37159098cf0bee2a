#pragma once
// One UAV's local problem of a round (local_planner.h builds it) and what
// is done with it: the fallback ladder of solves, the shortfall of a plan
// solved with elastic split rows, and the prices read off the split rows'
// multipliers. Each is a function of the problem alone, tested alone.

#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "formation/model/formation_problem.h"
#include "formation/planning/round_report.h"
#include "formation/solver/interior_point_solver.h"

namespace formation::planning {

// The local problem of a round, with what its rows mean to the planner.
struct RoundProblem {
  model::FormationProblemData data;
  // (tag, stage) of each split row (collision or link) → the coupling it splits.
  std::map<std::pair<model::RowTag, int>, CouplingKey> coupling_row;
  // Indices into data.rows of the link splits' rows: along the link and
  // the lateral trust region across it.
  std::set<size_t> link_rows;
  // A coupled neighbour is guarded (coupling.h, guard_stage): its pins and
  // cones are balls and cones a fraction of a metre across around the
  // previous round's plan, which meets every one of them, so the elastic
  // attempts start from that plan too (a cold start, from the rollout, fails
  // to find them where a formation guards several neighbours at once).
  bool guarded = false;
  // Indices into data.rows of the guards' pins and cones (coupling.h,
  // guard_stage): the collision's. A guarded link's reach ball is not one.
  std::set<size_t> collision_guard_rows;
  // The collision split rows' scale, d_min [m]: a half-space row's value is
  // its violation in units of it.
  double split_scale = 1;
};

// Whether a half-space row is the link split's (its tag names the link's
// family, model::RowTag); the others are collision splits or guards.
bool is_link_split(const model::InequalityRow& row);

// The rows of attempt `attempt` of the ladder: 0 and 1 as built; 2 with the
// link splits elastic on the threat slack e (an exact ℓ1 penalty:
// connectivity yields to feasibility, say a UAV in the middle of a chain
// whose two links both need shortening, which only the chain's ends can
// do), their lateral trust rows kept (without them a squeezed chain drifts
// sideways and its next rounds start further out of range); 3 with the
// collision splits elastic too, on the fallback slack (a UAV that cannot
// meet its share of every separation, say two neighbours converging on it
// from both sides, gives up as little of it as it can rather than flying
// its old plan into them; a separation is not the threats' to relax), the
// guards' pins and cones with them, each scaled so that a unit of the slack
// is split_scale metres past it as past a split (a repair another
// neighbour's pin blocks trades with the pin metre for metre at its
// boundary, not at the pin's 0.25 m to the unit), and no lateral rows (at a
// link's limit they pin hard). A guarded link's reach ball stays rigid.
model::FormationProblemData attempt_rows(const RoundProblem& problem, int attempt);

// The previous round's (or step's) solve to start from, `shift` stages on.
struct WarmStart {
  const model::FormationProblem* problem = nullptr;
  const solver::PrimalDualPoint* solution = nullptr;
  int shift = 0;
};
struct LadderSolve {
  std::unique_ptr<model::FormationProblem> problem;  // of the last attempt
  solver::SolverResult result;
};
// Solves attempt after attempt until a plan is usable: warm (when `warm`
// is given), cold, then the elastic attempts (2 only with link rows), warm
// when the problem is guarded and `warm` is given, cold otherwise.
// Fills the report's solve fields (solved, status, outcome, usable,
// fallback, iterations, solve_ms).
LadderSolve solve_with_fallbacks(solver::InteriorPointSolver& solver, const RoundProblem& problem,
                                 const WarmStart* warm, RoundReport& report);

// How far the plan x of an elastic attempt falls short of its split and
// guard rows [m], collision (the collision splits, pins and cones) and link
// (the link splits) apart (0: met); the elastic variables are not counted,
// what is measured is the rows' own distance.
struct SplitShortfall {
  double collision_m = 0, link_m = 0;
};
SplitShortfall split_shortfall(model::FormationProblem& problem, const Eigen::VectorXd& x);

// The price of each coupling per stage: the multiplier of its split row per
// metre of the unscaled row, at most `cap`; 0 where it has no row. Every
// coupling in `prices` is set, its vector resized to the horizon.
void read_prices(const model::FormationProblem& problem, const solver::PrimalDualPoint& solution,
                 const RoundProblem& rows, double cap, std::map<CouplingKey, std::vector<double>>& prices);

}  // namespace formation::planning
