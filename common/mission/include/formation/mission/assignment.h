#pragma once
// Who is in the formation and what each member does (docs/faults.md,
// "Reconfiguration"). When a UAV leaves (killed, or lost by the ground
// station) or comes back, every survivor computes the new formation with
// `assign` from the same two inputs: the scenario file and the set of
// members the ground station announced with the epoch. Positions are not
// an input: under a short radio nobody knows everyone's, while everyone
// knows the scenario. So the rule is a function of who is left, not of
// history: a UAV that missed an epoch gets the same answer from the next
// one, and a UAV that comes back gets its old place back.
//
// The rule:
//  1. Slots: the formation keeps the |members| slots of the file nearest the
//     leader (closed around it: a lost UAV's hole is filled from outside),
//     and the members are assigned to them by a minimum-cost assignment,
//     cost = ‖own file slot − candidate slot‖ (leader frame, metres) plus
//     kRoleMismatch when the candidate slot was planned for another role.
//  2. Targets: each member jammer keeps its file target. A threat whose file
//     jammers all left goes to the member jammer of the same role with the
//     fewest targets (ties: the one whose new slot is nearest the lost
//     jammer's file slot, then the lower id). Without such a member it is
//     uncovered, and said so.

#include <Eigen/Core>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/scenario.h"

namespace formation::mission {

// Metres of slot distance that a UAV of the wrong role is worth in rule 1.
constexpr double kRoleMismatch = 1000.0;

struct Assignment {
  int epoch = 0;
  std::set<int> members;                            // UAV ids
  std::map<int, Eigen::Vector3d> slots;             // member → slot (leader frame)
  std::map<int, std::vector<std::string>> targets;  // member jammer → threat ids
  std::vector<std::string> uncovered;               // threats no member jammer works against
};

// The formation of the file: every UAV a member, in its own slot.
Assignment initial_assignment(const model::Scenario& scenario);
// The rule above for `members` (ids of the file; others are ignored).
Assignment assign(const model::Scenario& scenario, const std::set<int>& members, int epoch);
// `scenario` (a copy of the file's) flown under the assignment: members
// take their slots and targets, the others leave the formation's centre.
void apply_assignment(const Assignment& assignment, model::Scenario& scenario);
// A trajectory row's record of the formation its UAV flew (metrics.h).
void record_assignment(const model::UavSpec& flown, int epoch, model::TrajectoryRow& row);
// One line for logs and events.csv: "members 1 2 4; slots 1:(0,0,0) …; targets 4:radar-1+radar-2".
std::string describe(const Assignment& assignment);

// Minimum-cost assignment of rows to distinct columns (rows ≤ columns):
// column of each row. The Hungarian method with potentials, O(n² m).
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

}  // namespace formation::mission
