#pragma once
// A missile jammer's shield coupled to the jammer's own variable
// (model.shield: coupled; docs/distributed.md, "Jamming and shielding").
// In the joint problem a beneficiary's exposure E(p, o) depends on its own
// position p and on its shield's o; the agents coordinate it by block
// Jacobi on that cost: in round r the beneficiary takes o from the jammer's
// round r − 1 plan, and the jammer takes E(q, ·) into its own cost with q
// the beneficiary's round r − 1 plan. The jammer's gradient of that term at
// its plan is the sensitivity of the beneficiary's optimal cost to the
// shield (the envelope theorem: o enters the beneficiary's cost only), so
// a fixed point of the rounds meets the joint problem's stationarity in
// both p and o.

#include <vector>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"

namespace formation::planning {

// The scenario index of the UAV that shields `site` (the first live
// missile jammer of it in the scenario's order, as the builders take it),
// or −1 for none.
int shielding_jammer(const model::Scenario& s, const model::Threat& site, const std::vector<model::VehicleState>& states);

// The shield of every exposure term of a beneficiary's problem moved to its
// jammer's plan (`plans` and `states` by scenario index).
void shield_at_plans(std::vector<model::ExposureTerm>& terms, const std::vector<model::Plan>& plans,
                     const std::vector<model::VehicleState>& states, double dt);

// UAV `u`'s exposure to the sites jammer `jammer` shields, as terms of the
// jammer's problem (its vehicle 0): which stages have a term is decided as
// u's own builder decides it, from `step_plan` (u's plan of the step's
// first round); the exposed position is `plan` (u's round r − 1 plan).
// `t`: the step's time.
std::vector<model::ExposureTerm> beneficiary_terms(const model::Scenario& s, int jammer, int u,
                                                   const model::Plan& step_plan, const model::Plan& plan,
                                                   const std::vector<model::VehicleState>& states, double t);

}  // namespace formation::planning
