// The mission's cost (stage_cost.h) is the planner's weighted sum: at the
// points of a planned horizon it adds up to the formation problem's own
// objective, and its slack and exposure terms are what the rows and the
// exposure model say at a state.

#include "formation/model/stage_cost.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario_file.h"
#include "near_threats_scenario.h"

namespace formation::model {
namespace {

// Every threat kind within the horizon's reach (model_derivatives_test's geometry).
// The rows of stage k of the planner's point x, at the time that stage reaches.
std::vector<TrajectoryRow> rows_at(const FormationProblem& problem, const Eigen::VectorXd& x, const Scenario& s,
                                   int k) {
  std::vector<TrajectoryRow> rows;
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const int o = problem.var(k, static_cast<int>(i));
    TrajectoryRow r;
    r.t = (k + 1) * s.time.dt;
    r.id = s.uavs[i].id;
    r.p = x.segment<3>(o + FormationProblem::kPx);
    r.v = x[o + FormationProblem::kV];
    r.omega = x[o + FormationProblem::kOmega];
    r.vz = x[o + FormationProblem::kVz];
    r.role = s.uavs[i].role;
    rows.push_back(r);
  }
  return rows;
}

// Over a whole horizon, the stage costs of its points add up to the
// problem's objective: tracking, effort, energy and missile exposure are
// the planner's terms, weighted as it weighs them. (The slack is a variable
// of the problem, checked against the rows below.)
TEST(StageCost, TheStagesOfAPlannedHorizonAddUpToThePlannersObjective) {
  Scenario s = fixtures::near_threats();
  s.weights.energy = 2e-5;
  s.weights.threat_violation = 0;
  const WorldSnapshot w = initial_world(s);
  FormationProblem problem(build_centralized(w, Policy::kFormation));
  Eigen::VectorXd x(problem.dimensions().num_variables);
  problem.initial_point(x);
  double planner = 0;
  ASSERT_TRUE(problem.objective(x, planner));
  StageCost sum;
  for (int k = 0; k < s.time.horizon; ++k) {
    const auto step = rows_at(problem, x, s, k);
    const auto jammers = jammers_of(s, step);
    for (size_t i = 0; i < s.uavs.size(); ++i)
      sum += stage_cost(s, static_cast<int>(i), step[i], step[i].t, step, jammers);
  }
  EXPECT_GT(sum.missile_exposure, 0) << "the geometry puts a UAV in the missile's range";
  EXPECT_GT(sum.energy, 0);
  EXPECT_NEAR(sum.total(), planner, 1e-9 * std::abs(planner));
}

// The slack is the largest violation of a terrain or keep-out row, times ρ
// and the UAV's weight; none outside every threat.
TEST(StageCost, TheSlackIsTheLargestViolationOfATerrainOrKeepOutRow) {
  const Scenario s = parse_scenario(R"(
name: slack
time: {dt: 1.0, duration: 10, horizon: 4}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2}
safety: {d_min: 40, comm_range: 3000, link_margin: 500}
leader: {position: [0, 0, 500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 500], speed: 40, weight: 0.5}
threats:
  - {id: r1, type: radar, position: [0, 0, 0], range: 1000, jammed_range: 300}
  - {id: hill, type: mountain, center: [5000, 0], radius: 400, sides: 6, height: 900}
)",
                                    "slack.yaml");
  TrajectoryRow r;
  r.id = 1;
  r.v = 40;
  r.p = {600, 0, 0};  // 600 m from the radar: 1 − 0.36 inside its range
  const std::vector<TrajectoryRow> alone = {r};
  EXPECT_NEAR(stage_cost(s, 0, r, 0, alone, {}).slack, s.uavs[0].weight * s.weights.threat_violation * (1 - 0.36), 1e-9);
  r.p = {3000, 0, 2000};  // beyond the radar, far from the hill
  EXPECT_EQ(stage_cost(s, 0, r, 0, {r}, {}).slack, 0);
  r.p = {5000, 0, 100};  // over the hill's centre, 100 m up: its footprint indicator (1) above 100 / (900 + clearance)
  const double bound = 900 + s.safety.terrain_clearance;
  EXPECT_NEAR(stage_cost(s, 0, r, 0, {r}, {}).slack, s.uavs[0].weight * s.weights.threat_violation * (1 - 100 / bound), 1e-3);
}

}  // namespace
}  // namespace formation::model
