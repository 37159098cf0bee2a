#pragma once
// Where a vehicle can be within the horizon, from the limits alone: the
// test that decides which pairs need collision rows (both builders and the
// distributed planner), so a pair is coupled when it could meet, not merely
// when it is near (docs/model.md, "Which pairs are coupled").
//
// A vehicle flying straight on at its current speed is at
//   n(k) = p0 + k Δt v0 (cos ψ0, sin ψ0, 0)
// after k steps. Any admissible control sequence (speed in [v_min, v_max],
// |Δv| ≤ dv_max per step from v0, |ω| ≤ ω_max, |v_z| ≤ climb_max) keeps it
// within straight_line_deviation(k) of n(k): stage j's velocity differs from
// the straight one by at most max over the admissible speeds v of
// |v e(ψ_j) − v0 e(ψ0)| with |ψ_j − ψ0| ≤ j ω_max Δt, summed over the steps,
// and the climb adds k Δt climb_max at right angles. The bound ignores that
// a turn and a speed change share the same steps, so it is not tight, but
// it is sound, and it is far tighter than "v_max for the whole horizon in
// any direction" (2100 m against 790 m for the paper's limits at 40 m/s).

#include <Eigen/Core>

#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"

namespace formation::model {

// n(steps) above.
Eigen::Vector3d straight_line_position(const VehicleState& state, double dt, int steps);
// The radius around n(steps) that holds every position reachable in `steps`.
double straight_line_deviation(const VehicleLimits& limits, double dt, double speed0, int steps);

// The first stage k (0-based: the position after k + 1 steps) of the
// horizon at which vehicles a and b could be within `distance` of each
// other, or -1 if they cannot be at any stage. A state `age` steps old is
// propagated age + k + 1 steps. Symmetric in (a, b) to the bit, so the two
// sides of a pair decide alike from the same two states.
int first_stage_within(const Scenario& s, const VehicleState& a, int age_a, const VehicleState& b, int age_b,
                       double distance);

// Whether vehicles a and b, two states of the same instant, could be within
// `distance` of each other `steps` steps later (0: now). Symmetric in (a, b)
// to the bit, as first_stage_within: the test that decides which pairs
// exchange their states (planning/state_scope.h).
bool could_be_within(const VehicleLimits& limits, double dt, const VehicleState& a, const VehicleState& b,
                     int steps, double distance);

// The distance under which a pair is coupled for collision: d_min and a
// margin of d_min for what the plan's own feasibility tolerance and the
// guard slack may take.
double collision_coupling_distance(const Scenario& s);

}  // namespace formation::model
