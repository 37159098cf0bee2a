#pragma once
// The two problem builders over the same model (formation_problem.h):
//  - build_centralized: every live UAV in one NLP, exact pair coupling;
//  - build_local: one UAV's NLP, its neighbours' plans given, each coupling
//    constraint replaced by this UAV's share of it (docs/distributed.md).
// Both evaluate the threat parameters (radar effective range, shielding
// jammer position) on the previous plans, so the NLP stays smooth.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <tuple>
#include <vector>

#include "formation/model/communication_graph.h"
#include "formation/model/formation_problem.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "formation/solver/result.h"

namespace formation::model {

// A predicted plan: positions and controls at stages k = 0..K−1, the
// position being the one reached at t0 + (k+1)Δt.
struct Plan {
  double t0 = 0;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Control> controls;
  bool empty() const { return positions.empty(); }
};

// The plan one step later: drop the first stage, repeat the last control.
Plan shift_plan(const Plan& plan, double dt);
// Straight flight at the current speed and heading.
Plan extrapolate(const VehicleState& state, double t0, int horizon, double dt);
// Position planned for stage k, extrapolated past the end of the plan.
Eigen::Vector3d planned_position(const Plan& plan, int k, const VehicleState& fallback, double dt);

enum class Policy {
  kFormation,  // the paper's model: roles, threats, links
  kNaive,      // fly the slots; ignore radars, missiles and links (terrain and collision kept)
  // Ablations of the paper's model (docs/results.md), each with one part off:
  kNoLinks,    // no backbone link rows: connectivity is left to chance
  kNoJamming,  // jammers fly their slots and jam nobody in the plan: every
               // radar keeps its full range, no missile site is shielded
};

// What a builder sees at the current time t: every UAV of the scenario
// (by index), its state and its previous plan (possibly empty).
struct WorldSnapshot {
  const Scenario* scenario = nullptr;
  double t = 0;
  std::vector<VehicleState> states;
  std::vector<Plan> plans;
};

// The world before the first step: every UAV at its initial state, its plan
// that state extrapolated over the horizon (t = 0).
WorldSnapshot initial_world(const Scenario& scenario);

// `linkable(id_a, id_b)`: whether a link in range may carry a backbone
// edge (false for a cut link); every link may when not given.
FormationProblemData build_centralized(const WorldSnapshot& world, Policy policy,
                                       const std::function<bool(int, int)>& linkable = {});

// One UAV's own part of the problem: its vehicle, its terrain, keep-out and
// |Δv| rows and its missile exposure, with the neighbours' plans (the
// scenario indices in `neighbours`, whose data it received this round)
// frozen where they shape a threat (jamming, shielding). The coupling rows
// with those neighbours are the planner's (common/planning/).
FormationProblemData build_local(const WorldSnapshot& world, int self, const std::vector<int>& neighbours,
                                 Policy policy);

// The distance a pair must keep at stage k, given the distance d_prev its
// previous plans reach there: d_min, relaxed while recovering from a
// violation (docs/model.md). Used by both builders and the planner.
double collision_requirement(const Scenario& s, double d_prev, int k);
// How far stage k of a plan may still be from a bound its previous plan
// violated, 0.25 k² m (what a UAV turning at its rate limit gains sideways).
double recovery(int k);
// The longest distance a backbone link may reach at stage k.
double link_requirement(const Scenario& s, double d_prev, int k);
// The tag of a row between UAV ids a and b (or a and threat b), for warm starts.
inline RowTag row_tag(RowKind kind, int a, int b) { return {kind, a, b}; }

// Plan of vehicle i of a solved problem.
Plan plan_of(const FormationProblem& problem, const Eigen::VectorXd& x, int vehicle, double t0);

// Warm start for `to` from the solution of `from`, matching vehicles by id
// and rows by (tag, stage); `stage_shift` = 1 for the next control step,
// 0 for another round at the same step.
solver::PrimalDualPoint map_warm_start(const FormationProblem& from,
                                       const solver::PrimalDualPoint& solution,
                                       FormationProblem& to, int stage_shift);

// A warm start from primal values only (a plan assembled elsewhere): x
// clipped into its bounds, elastic variables fitted, slacks from g(x),
// multipliers small and centred (complementarity kept off zero).
solver::PrimalDualPoint primal_warm_start(FormationProblem& to, Eigen::VectorXd x);

}  // namespace formation::model
