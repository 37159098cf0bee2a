#pragma once
// The limits a scenario's numbers must keep, each for a reason of the
// model or of the solver, never of a sample file (docs/model.md, "Limits";
// the keys and their ranges: docs/scenario-schema.md). One place, used by
// the scenario parser, the operator's `add` command and the DDS checks, so
// one malformed threat gets one refusal text wherever it comes from.

#include <optional>
#include <string>

#include "formation/model/scenario.h"

namespace formation::model::limits {

// The model is flat (a local tangent frame, as the paper's): 1000 km from
// its origin the Earth has dropped 78 km below it. Beyond that a position
// is a unit mistake, not a place.
constexpr double kHorizontalM = 1e6;
// Altitudes: the energy model (c1 v³ + c2 / v) has one air density; at 20 km
// the air is 7 % as dense as at sea level. The floor is the lowest dry land
// (Dead Sea shore, −430 m), rounded.
constexpr double kAltitudeMaxM = 2e4;
constexpr double kAltitudeMinM = -500;
// The energy model is the subsonic drag polar: nothing flies it above the
// speed of sound (340 m/s at sea level).
constexpr double kSpeedMaxMps = 340;
// A range, radius or distance larger than the frame is a unit mistake.
constexpr double kLengthM = 2e6;
// The control period: every step is one solve per UAV and one exchange over
// the radio, so a period below 10 ms is not a formation's (and 1e-300 s is
// a unit mistake); the longest is set by the turn and the radio range
// (yaw_rate_max_deg · dt ≤ 180°, v_max · dt ≤ comm_range).
constexpr double kStepMinS = 0.01;
// Objective weights: the squared terms of the cost would reach 1e12 times
// the others, beyond what the Newton step resolves in double precision.
constexpr double kWeightMax = 1e6;

// What is wrong with a value: the field ("range", "position[2]") and why.
struct Refusal {
  std::string field;
  std::string what;
};

// The one rule set of a threat, whatever carried it (file, `add`, DDS).
std::optional<Refusal> check_threat(const Threat& threat);

// A point of the frame (a UAV, the leader, a waypoint, a threat site).
std::optional<Refusal> check_point(const Eigen::Vector3d& p);

}  // namespace formation::model::limits
