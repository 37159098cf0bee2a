#pragma once
// The two problem builders over the same model (formation_problem.h):
//  - build_centralized: every live UAV in one NLP, exact pair coupling;
//  - build_local: one UAV's NLP, its neighbours' plans given, each coupling
//    constraint replaced by this UAV's share of it (docs/distributed.md).
// Both evaluate the threat parameters (radar effective range, shielding
// jammer position) on the previous plans, so the NLP stays smooth.

#include <Eigen/Core>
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
};

// What a builder sees at the current time t: every UAV of the scenario
// (by index), its state and its previous plan (possibly empty).
struct WorldSnapshot {
  const Scenario* scenario = nullptr;
  double t = 0;
  std::vector<VehicleState> states;
  std::vector<Plan> plans;
};

FormationProblemData build_centralized(const WorldSnapshot& world, Policy policy);

// Share of a coupling constraint owned by this UAV, per stage: σ in (0, 1)
// of the distance budget (collision) or of the link radius (link range).
// The owner is the UAV with the lower id; both sides keep σ_self + σ_other = 1.
struct CouplingKey {
  int other_id = 0;
  RowKind kind = RowKind::kHalfSpace;  // kHalfSpace (collision) or kBall (link)
  bool operator<(const CouplingKey& o) const {
    return std::tie(other_id, kind) < std::tie(o.other_id, o.kind);
  }
};
using CouplingShares = std::map<CouplingKey, std::vector<double>>;

// `neighbours`: scenario indices of the UAVs whose data this UAV received
// over a live link this step (the radio filter is the caller's job).
// `base` is this UAV's own plan the split is computed around (its latest).
FormationProblemData build_local(const WorldSnapshot& world, int self,
                                 const std::vector<int>& neighbours, const Plan& base,
                                 CouplingShares& shares, Policy policy);

// The dual price of every coupling row of a local problem's solution, per
// (neighbour, kind), per stage: the multiplier of the unscaled constraint
// (cost per metre). Absent stages are 0.
std::map<CouplingKey, std::vector<double>> coupling_prices(const FormationProblem& problem,
                                                           const solver::PrimalDualPoint& solution);
// Moves this UAV's share toward equal prices (the price update of docs/distributed.md).
void update_shares(CouplingShares& shares, const std::map<CouplingKey, std::vector<double>>& own,
                   const std::map<CouplingKey, std::vector<double>>& theirs_by_other_id);
void shift_shares(CouplingShares& shares);

// Plan of vehicle i of a solved problem.
Plan plan_of(const FormationProblem& problem, const Eigen::VectorXd& x, int vehicle, double t0);

// Warm start for `to` from the solution of `from`, matching vehicles by id
// and rows by (tag, stage); `stage_shift` = 1 for the next control step,
// 0 for another round at the same step.
solver::PrimalDualPoint map_warm_start(const FormationProblem& from,
                                       const solver::PrimalDualPoint& solution,
                                       FormationProblem& to, int stage_shift);

}  // namespace formation::model
