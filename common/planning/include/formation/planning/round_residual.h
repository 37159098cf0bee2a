#pragma once
// When a step's rounds may end (docs/distributed.md, "Rounds that stop on a
// residual"): how far one UAV's round moved its plan, its shares and its
// prices, and the limits on a step's rounds.
//
// A UAV ends its step after round r ≥ min when its own round r settled
// (moved less than the tolerance, on exact data, with a plan that met its
// rows) and every neighbour it reads sent exact round r − 1 data that was
// settled or that neighbour's last; at round max in any case. Its last plan
// goes out marked `last` (messages.h) and stands for every later round of
// the step, so neighbours still planning split against a plan that no
// longer moves. Each UAV decides from what it received: in lockstep the
// same bits on every transport, so the decision is deterministic.

#include <map>
#include <vector>

#include <Eigen/Core>

#include "formation/planning/coupling_key.h"

namespace formation::planning {

// The most exchange rounds a step may run (command lines refuse more).
constexpr int kMaxRounds = 50;

// How many exchange rounds a step runs. Fixed: exactly `max`. Until
// settled: at least `min`, at most `max`, and stops in between as above.
struct RoundLimits {
  int min = 3;
  int max = 3;
  bool until_settled = false;
  static RoundLimits fixed(int rounds) { return {rounds, rounds, false}; }
  static RoundLimits settling(int min, int max) { return {min, max, true}; }
};

// What a settled round moved at most: a planned position [m], and, at the
// stages where this side's price of the coupling is at least `price_floor`
// (cost per metre) before or after, a share σ and a price relative to the
// larger of its two values. Elsewhere the row binds on neither round: its
// share and its price (the barrier's multiplier of an inactive row) move
// nothing. The plans and prices come from solves at the paper's loose
// tolerance ξ = 0.01 (docs/distributed.md): a plan re-solved from a nearby
// start moves by metres at the stages its cost hardly shapes (2.7 m at the
// median, 6.9 m at the 90th percentile, in rounds 5–10 of the paper
// mission), and a price's digits after the first are noise.
struct ResidualTolerance {
  double plan_m = 10.0;
  double share = 0.05;
  double price_rel = 0.25;
  double price_floor = 1e-3;
};

struct RoundResidual {
  double plan_m = 0;  // max over stages ‖P^r_k − P^{r−1}_k‖ [m]
  double share = 0;   // max over couplings and priced stages |σ^r − σ^{r−1}|
  double price = 0;   // max over couplings and priced stages |λ^r − λ^{r−1}| / max(λ^r, λ^{r−1}, floor)
  bool within(const ResidualTolerance& tol) const {
    return plan_m <= tol.plan_m && share <= tol.share && price <= tol.price_rel;
  }
};

// The residual between two rounds' plans (positions of the same stages)
// and their shares and prices by coupling. A coupling in only one of the
// two rounds (just coupled) counts as a change of 1 in share and price; a
// plan of another length as infinitely far.
RoundResidual round_residual(const std::vector<Eigen::Vector3d>& plan_before,
                             const std::vector<Eigen::Vector3d>& plan_after,
                             const std::map<CouplingKey, std::vector<double>>& shares_before,
                             const std::map<CouplingKey, std::vector<double>>& shares_after,
                             const std::map<CouplingKey, std::vector<double>>& prices_before,
                             const std::map<CouplingKey, std::vector<double>>& prices_after, double price_floor);

}  // namespace formation::planning
