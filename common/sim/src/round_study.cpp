#include "formation/sim/round_study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "swarm_engine.h"

namespace formation::sim {

using planning::LocalPlanner;
using planning::plan_usable;
using planning::solver_settings_for;

namespace {

// The swarm flown closed loop up to `step` (its faults and threats of
// `step` applied), and the snapshot the study starts from: every live
// UAV's state and round-0 (shifted) plan.
model::WorldSnapshot fly_to(Swarm& swarm, const model::Scenario& s, int step, const SwarmOptions& options) {
  for (int k = 0; k < step; ++k) {
    swarm.apply_faults(k, nullptr);
    swarm.refresh_threats(k);
    swarm.start(k, options.round_limits(), false);
    while (swarm.advance()) {
    }
  }
  swarm.apply_faults(step, nullptr);
  swarm.refresh_threats(step);
  model::WorldSnapshot world;
  world.scenario = &s;
  world.t = step * s.time.dt;
  for (const auto& uav : s.uavs) {
    world.states.push_back(model::initial_state(uav));
    world.states.back().alive = false;
    world.plans.emplace_back();
  }
  for (const LocalPlanner* p : swarm.planners()) {
    world.states[p->index()] = p->state();
    world.plans[p->index()] = p->plan();
  }
  return world;
}

// The joint plan made of each planner's last local solution, the joint
// solution's elsewhere.
Eigen::VectorXd joint_of_planners(const Swarm& swarm, const model::FormationProblem& joint,
                                  const std::map<int, int>& joint_vehicle, Eigen::VectorXd x) {
  for (const LocalPlanner* p : swarm.planners()) {
    if (!p->last_problem()) continue;
    const model::FormationProblem& local = *p->last_problem();
    const int i = joint_vehicle.at(p->id());
    for (int k = 0; k < joint.horizon(); ++k)
      x.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i)) =
          p->last_solution().x.segment<model::FormationProblem::kVarsPerStage>(local.var(k, 0));
  }
  return x;
}

// The joint problem of the snapshot, solved twice: cold, and from the
// planners' own starting point (each one's previous-step solution,
// shifted, as its first round starts); the better answer is the
// reference, so a bad cold start of the nonconvex joint problem does not
// flatter the rounds. Both answers are judged alike: the formation's cost
// with the exact ℓ1 penalty of the elastic rows (an interior point carries
// e slightly above it).
solver::SolverResult solve_joint(const Swarm& swarm, const model::Scenario& s, model::FormationProblem& joint,
                                 const std::map<int, int>& joint_vehicle, double& judged_objective) {
  solver::InteriorPointSolver solver(planning::joint_solver_settings_for(s));
  Eigen::VectorXd start(joint.dimensions().num_variables);
  joint.initial_point(start);
  for (const LocalPlanner* p : swarm.planners()) {
    if (!p->last_problem()) continue;
    const solver::PrimalDualPoint mapped = model::map_warm_start(*p->last_problem(), p->last_solution(), joint, 1);
    const int i = joint_vehicle.at(p->id());
    for (int k = 0; k < joint.horizon(); ++k)
      start.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i)) =
          mapped.x.segment<model::FormationProblem::kVarsPerStage>(joint.var(k, i));
  }
  solver::PrimalDualPoint warm = model::primal_warm_start(joint, start);
  solver::SolverResult cold = solver.solve(joint, nullptr);
  const solver::SolverResult from_plans = solver.solve(joint, &warm);
  const auto judged = [&](const solver::SolverResult& r) {
    Eigen::VectorXd x = r.solution.x;
    joint.fit_elastic(x, 0.0);
    double f = 0;
    joint.objective(x, f);
    return plan_usable(r) ? f : std::numeric_limits<double>::infinity();
  };
  if (judged(from_plans) < judged(cold)) cold = from_plans;
  judged_objective = judged(cold);
  return cold;
}

// How far a pair row is from its bound at x, in metres (> 0: violated).
double pair_excess(const model::FormationProblem& joint, const Eigen::VectorXd& x, const model::InequalityRow& row) {
  const double d = (joint.position(x, row.stage, row.vehicle) - joint.position(x, row.stage, row.other)).norm();
  return row.kind == model::RowKind::kPairCollision ? row.bound - d : d - row.bound;
}

}  // namespace

OpenLoopStudy study_rounds(const model::Scenario& s, int step, planning::RoundLimits limits,
                           const SwarmOptions& options) {
  OpenLoopStudy study;
  study.step = step;
  Swarm swarm(s, options);
  const model::WorldSnapshot world = fly_to(swarm, s, step, options);
  // Round 0 and the radio; every round after it goes out, to be judged.
  swarm.start(step, limits, true);
  swarm.advance();
  swarm.advance();
  model::FormationProblem joint(model::build_centralized(world, model::Policy::kFormation));
  std::map<int, int> joint_vehicle;  // UAV id → vehicle of the joint problem
  for (int i = 0; i < joint.num_vehicles(); ++i) joint_vehicle[joint.data().vehicles[i].id] = i;
  const solver::SolverResult joint_result = solve_joint(swarm, s, joint, joint_vehicle, study.joint_objective);
  study.joint_converged = solver::succeeded(joint_result.status);

  const auto& rows = joint.data().rows;
  Eigen::VectorXd g(joint.dimensions().num_inequalities);
  joint.inequalities(joint_result.solution.x, g);
  for (const auto& row : rows) {
    if (row.kind == model::RowKind::kPairCollision) {
      ++study.collision_rows;
      study.binding_collision += pair_excess(joint, joint_result.solution.x, row) > -1.0;
    } else if (row.kind == model::RowKind::kPairLink) {
      ++study.link_rows;
      study.binding_link += pair_excess(joint, joint_result.solution.x, row) > -1.0;
    }
  }
  for (int r = 1; r <= limits.max; ++r) {
    swarm.advance();
    OpenLoopRound out;
    out.round = r;
    out.planned = swarm.planned_round(r);
    if (out.planned == 0) break;  // every UAV settled at an earlier round: the step is planned
    out.holds = swarm.holds_in_round(r);
    // The joint plan the rounds reached, from each planner's last solution.
    Eigen::VectorXd x = joint_of_planners(swarm, joint, joint_vehicle, joint_result.solution.x);
    joint.fit_elastic(x, 0.0);
    joint.objective(x, out.objective);
    out.gap = (out.objective - study.joint_objective) / std::max(1e-12, std::abs(study.joint_objective));
    for (const auto& row : rows)
      if (row.kind == model::RowKind::kPairCollision || row.kind == model::RowKind::kPairLink)
        out.max_violation_m = std::max(out.max_violation_m, pair_excess(joint, x, row));
    study.rounds.push_back(out);
  }
  return study;
}

}  // namespace formation::sim
