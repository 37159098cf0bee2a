// The paper scenario end to end (shortened for CI, see tests/CMakeLists.txt):
// safety invariants hold and the formation policy is detected and exposed
// strictly less than the naive baseline on the same scenario; and the
// reference's link fallback on a link no plan can keep.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "formation/model/formation_problem.h"
#include "formation/model/metrics.h"
#include "formation/model/problem_builder.h"
#include "formation/model/vehicle.h"
#include "formation/planning/local_planner.h"
#include "formation/planning/solve_outcome.h"
#include "formation/solver/interior_point_solver.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "reference_mission.h"

namespace formation {
namespace {

constexpr int kSteps = 80;  // the first 80 s: radar 1 and 2, missile 1 and 2 all active

struct Runs {
  model::Scenario scenario;
  model::MissionResults formation, naive;
  reference::MissionLog log;
};

const model::Scenario& paper() {
  static const model::Scenario s = model::load_scenario(FORMATION_PAPER_SCENARIO);
  return s;
}

const Runs& runs() {
  static const Runs r = [] {
    Runs out;
    out.scenario = paper();
    reference::MissionOptions options;
    options.max_steps = kSteps;
    out.log = reference::run_reference_mission(out.scenario, options);
    out.formation = model::compute_results(out.scenario, out.log.trajectory, out.log.solver, 0, "formation");
    options.policy = model::Policy::kNaive;
    const auto naive = reference::run_reference_mission(out.scenario, options);
    out.naive = model::compute_results(out.scenario, naive.trajectory, naive.solver, 0, "naive");
    return out;
  }();
  return r;
}

TEST(ReferenceMission, KeepsSeparationTerrainAndConnectivity) {
  const auto& r = runs().formation;
  EXPECT_EQ(r.steps, kSteps);
  EXPECT_GE(r.min_separation_m, runs().scenario.safety.d_min);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.terrain_clearance_min_m, 0.0);
  EXPECT_DOUBLE_EQ(r.connected_fraction, 1.0);
  EXPECT_GT(r.lambda2_min, 0.0);
  EXPECT_EQ(r.solver.failures, 0);
}

TEST(ReferenceMission, LowerRadarAndMissileExposureThanNaive) {
  const auto& r = runs();
  EXPECT_LT(r.formation.p_r.overall, r.naive.p_r.overall);
  EXPECT_LT(r.formation.p_m.overall, r.naive.p_m.overall);
}

TEST(ReferenceMission, TrajectoryFileRoundTripsToTheSameResults) {
  const auto& r = runs();
  const auto path = std::filesystem::temp_directory_path() / ("reference-roundtrip-" + std::to_string(::getpid()) + ".csv");
  model::write_trajectory_csv(path.string(), r.log.trajectory);
  const auto rows = model::read_trajectory_csv(path.string());
  const auto again = model::compute_results(r.scenario, rows, r.log.solver, 0, "formation");
  EXPECT_NEAR(again.energy_j, r.formation.energy_j, 1e-6 * r.formation.energy_j);
  EXPECT_NEAR(again.min_separation_m, r.formation.min_separation_m, 1e-6);
  EXPECT_DOUBLE_EQ(again.p_r.overall, r.formation.p_r.overall);
  EXPECT_DOUBLE_EQ(again.p_m.overall, r.formation.p_m.overall);
  std::filesystem::remove(path);
}

// The link fallback: a backbone link no plan can keep (1 m between two
// UAVs about 400 m apart) fails the joint solve; with the links elastic the
// same problem solves, keeps separation, and says how far the link is
// stretched.
TEST(ReferenceMission, TheLinkFallbackSolvesWhereALinkCannotBeKept) {
  const model::Scenario& s = paper();
  const model::WorldSnapshot world = model::initial_world(s);
  model::FormationProblemData data = model::build_centralized(world, model::Policy::kFormation);
  const auto first_link = std::find_if(data.rows.begin(), data.rows.end(),
                                       [](const auto& r) { return r.kind == model::RowKind::kPairLink; });
  ASSERT_NE(first_link, data.rows.end());
  const int a = first_link->vehicle, b = first_link->other;
  for (auto& row : data.rows)
    if (row.kind == model::RowKind::kPairLink && row.vehicle == a && row.other == b) row.bound = 1.0;
  model::FormationProblem rigid(std::move(data));
  solver::InteriorPointSolver solver(planning::joint_solver_settings_for(s));
  EXPECT_EQ(planning::outcome_of(solver.solve(rigid)), planning::SolveOutcome::kFailed);

  const auto elastic = reference::with_elastic_links(rigid);
  ASSERT_NE(elastic, nullptr);
  const auto result = solver.solve(*elastic);
  ASSERT_NE(planning::outcome_of(result), planning::SolveOutcome::kFailed) << result.brief_report();
  const Eigen::VectorXd& x = result.solution.x;
  // Stretched by about their distance, and still apart.
  EXPECT_GT(reference::longest_link_shortfall(*elastic, x), s.safety.d_min);
  for (int k = 0; k < elastic->horizon(); ++k)
    for (int i = 0; i < elastic->num_vehicles(); ++i)
      for (int j = i + 1; j < elastic->num_vehicles(); ++j)
        EXPECT_GE((elastic->position(x, k, i) - elastic->position(x, k, j)).norm(), s.safety.d_min - 0.5)
            << "stage " << k << ", vehicles " << i << " and " << j;
  // The other links are kept.
  for (const auto& row : elastic->data().rows) {
    if (row.kind != model::RowKind::kPairLink || (row.vehicle == a && row.other == b)) continue;
    EXPECT_LE((elastic->position(x, row.stage, row.vehicle) - elastic->position(x, row.stage, row.other)).norm(),
              row.bound + 1.0);
  }
}

TEST(ReferenceMission, RepeatedRunsAreIdentical) {
  reference::MissionOptions options;
  options.max_steps = 10;
  const auto a = reference::run_reference_mission(paper(), options);
  const auto b = reference::run_reference_mission(paper(), options);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].p, b.trajectory[i].p);
    EXPECT_EQ(a.trajectory[i].v, b.trajectory[i].v);
  }
}

}  // namespace
}  // namespace formation
