// The paper scenario end to end (shortened for CI, see tests/CMakeLists.txt):
// safety invariants hold and the formation policy is detected and exposed
// strictly less than the naive baseline on the same scenario.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "formation/model/metrics.h"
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

const Runs& runs() {
  static const Runs r = [] {
    Runs out;
    out.scenario = model::load_scenario(FORMATION_PAPER_SCENARIO);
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

TEST(ReferenceMission, RepeatedRunsAreIdentical) {
  reference::MissionOptions options;
  options.max_steps = 10;
  const auto a = reference::run_reference_mission(runs().scenario, options);
  const auto b = reference::run_reference_mission(runs().scenario, options);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].p, b.trajectory[i].p);
    EXPECT_EQ(a.trajectory[i].v, b.trajectory[i].v);
  }
}

}  // namespace
}  // namespace formation
