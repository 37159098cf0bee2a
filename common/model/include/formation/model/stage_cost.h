#pragma once
// The weighted sum the planner minimizes (FormationProblem's objective, one
// stage of one vehicle), term by term, at a flown state: what results.json
// reports as the mission's cost, so that two runs compare on everything the
// planner weighs, exposure and slack included, and not on tracking and
// effort alone (docs/model.md, "The mission's cost").

#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/threat_geometry.h"
#include "formation/model/trajectory_row.h"

namespace formation::model {

// Each term as the planner weighs it: ω_i times its weight times the value.
struct StageCost {
  double tracking = 0;          // ω w_t ‖p − p_ref(t)‖²
  double speed = 0, turn = 0, climb = 0;  // ω uᵀ M u: w_s v², w_ω ω², w_z v_z²
  double energy = 0;            // ω w_e (c1 v³ + c2 / v) Δt
  double slack = 0;             // ω ρ e, e the largest terrain / radar keep-out violation (0 when none)
  double missile_exposure = 0;  // ω w_me Σ sites E(p) (docs/model.md, g3)
  double total() const { return tracking + speed + turn + climb + energy + slack + missile_exposure; }
  StageCost& operator+=(const StageCost& other);
};

// The jammers of a step's rows (every UAV that is not a reconnaissance one),
// as threat_geometry.h wants them.
std::vector<JammerPosition> jammers_of(const Scenario& s, const std::vector<TrajectoryRow>& step);

// The stage terms of UAV `u` (an index of `s`, the scenario as flown at
// time t: model::as_flown) at its row `r`. `step`: every row of that step,
// `jammers` = jammers_of(s, step). Terrain and keep-out rows, and missile sites,
// count as the planner builds them for a vehicle at r.p: a radar's range is
// its effective range given the jammers (its burn-through range for the
// radar's own jammer), a site's exposure is shielded by its first live
// jammer, and a site farther than its range + 1 km costs nothing.
StageCost stage_cost(const Scenario& s, int u, const TrajectoryRow& r, double t,
                     const std::vector<TrajectoryRow>& step, const std::vector<JammerPosition>& jammers);

}  // namespace formation::model
