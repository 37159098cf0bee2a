#pragma once
// The exchange rounds open loop: the swarm flown closed loop up to a step,
// then its rounds at that step compared round by round with the joint solve
// of the same snapshot (docs/results.md, "The rounds, open loop").

#include <vector>

#include "formation/model/scenario.h"
#include "formation/sim/swarm.h"

namespace formation::sim {

// The coordination itself, open loop: fly the swarm (closed loop, `options`)
// up to `step`, then run that step's rounds within `limits` from the same
// states and compare each round's plans with the joint solve of the same
// snapshot (build_centralized from the same states and round-0 plans).
// With fixed limits every UAV plans rounds 1..max; with rounds that stop on
// a residual each UAV stops where it settles, and the study ends at the
// round after which none plans any more: its last round is the one the
// residual stop flies.
struct OpenLoopRound {
  int round = 0;
  double objective = 0;      // the formation's cost of the joint plan the rounds reached
  double gap = 0;            // (objective − joint) / |joint|
  double max_violation_m = 0;  // largest violation of the true pair rows (collision, link) [m]
  int holds = 0;
  int planned = 0;           // UAVs that planned this round (the others had settled)
};
struct OpenLoopStudy {
  int step = 0;
  double joint_objective = 0;
  bool joint_converged = false;
  int collision_rows = 0, link_rows = 0;       // pair rows of the joint problem
  int binding_collision = 0, binding_link = 0; // of them, active at the joint solution (< 1 m slack)
  std::vector<OpenLoopRound> rounds;
};
OpenLoopStudy study_rounds(const model::Scenario& scenario, int step, planning::RoundLimits limits,
                           const SwarmOptions& options);

}  // namespace formation::sim
