#pragma once
// Between the model's types and the wire types of idl/formation.idl. What
// comes off the wire is checked before it reaches the model: a sample with
// a NaN, an unknown kind or impossible geometry is refused with the reason.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "formation.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/planning/messages.h"
#include "formation/planning/telemetry.h"

namespace formation::dds {

msg::Vec3 to_msg(const Eigen::Vector3d& p);
Eigen::Vector3d from_msg(const msg::Vec3& v);
bool finite(const msg::Vec3& v);

// The threat as published at simulated time `t` (sets `active`).
msg::Threat to_msg(const model::Threat& threat, double t, int order, int revision, int map_size);

// The threat a sample describes, or the reason it cannot be used.
struct ThreatOrError {
  std::optional<model::Threat> threat;
  std::string error;
};
ThreatOrError from_msg(const msg::Threat& sample);

// The planner's messages (common/planning/messages.h) on the wire, field by
// field: doubles are copied, never rounded, so a planner fed over DDS sees
// the same bits as one fed in process. The report fields of msg::UavState
// (counters, applied control) are the agent's and are left at zero here.
msg::UavState to_msg(const planning::StateMessage& m);
msg::PredictedPlan to_msg(const planning::PlanMessage& m);
msg::DualPrices to_msg(const planning::PriceMessage& m);
planning::StateMessage from_msg(const msg::UavState& m);
planning::PlanMessage from_msg(const msg::PredictedPlan& m);
// A coupling kind the planner does not know makes the sample unusable.
struct PricesOrError {
  std::optional<planning::PriceMessage> prices;
  std::string error;
};
PricesOrError from_msg(const msg::DualPrices& m);

// A round sample: the plan and the prices of one sender, with the ids, steps
// and rounds of the two inner samples those of the sample. The one check of
// it for the agents (and the fuzzer): empty, or why it cannot be used.
// `recipients`: recipients_text of the UAVs the round is for (node.h).
msg::RoundData round_sample(const planning::PlanMessage& plan, const planning::PriceMessage& prices,
                            const std::string& recipients);
std::string check_round(const msg::RoundData& m, int sender, int horizon);

// The station's connectivity report of a step: at most the type's bound of
// edges (model::wire::kEdges), and the count of all links in range.
msg::ConnectivityReport to_msg(int step, double t, const model::ConnectivitySample& sample);

// A planner's telemetry in a report sample, and back: every field copied.
msg::PlanningTelemetry to_msg(const planning::Telemetry& t);
planning::Telemetry from_msg(const msg::PlanningTelemetry& m);

// The one check of a UavState sample, for the agents and the ground
// station: the planner's state contract plus the report's applied control
// and its telemetry (finite, not negative, a known solve outcome).
std::string check_uav_state(const msg::UavState& m, int sender);

// The ground station's commands to the agents (msg::Command::kind).
enum class CommandKind { kStep, kStop, kStart, kKill, kCut, kRestore, kLoss, kAssign, kReplay };
// "replay" asks for the reports of steps `step` .. `step` + kReplayWindow − 1:
// below a state writer's history of 64 samples, so that a replay does not
// push its own samples out before they are delivered.
constexpr int kReplayWindow = 32;
const char* to_wire(CommandKind kind);
std::optional<CommandKind> command_kind_from_wire(const std::string& text);
// The reason a command sample cannot be used (wrong number of UAVs for its
// kind, unknown kind), or empty.
std::string check_command(const msg::Command& c);

}  // namespace formation::dds
