// The in-process swarm on scenarios where the couplings bind, its faults,
// and its determinism. Figures are recomputed from the flown trajectory.
#include "formation/planning/swarm.h"

#include <gtest/gtest.h>

#include "formation/model/metrics.h"

namespace formation::planning {
namespace {

model::Scenario scenario(const std::string& name) {
  return model::load_scenario(std::string(FORMATION_SCENARIO_DIR) + "/" + name + ".yaml");
}

model::MissionResults results_of(const model::Scenario& s, const SwarmLog& log) {
  return model::compute_results(s, log.trajectory, log.solver, log.wall_s, "distributed");
}

TEST(Swarm, CrossingUavsKeepDMinWhileSeparationBinds) {
  const model::Scenario s = scenario("crossing");
  SwarmOptions options;
  options.max_steps = 60;
  const SwarmLog log = run_swarm_mission(s, options);
  const auto r = results_of(s, log);
  EXPECT_EQ(r.steps, 60);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_separation_m, s.safety.d_min - 0.5);
  EXPECT_LT(r.min_separation_m, s.safety.d_min + 5.0) << "the case is meant to bind";
  EXPECT_EQ(log.holds, 0);
  EXPECT_EQ(log.solver.failures, 0);
}

TEST(Swarm, ShortRadioCrossingStaysSafe) {
  // 600 m radio: pairs meet as strangers whose plans already cross; the
  // elastic fallback must keep them apart, and say when it fell short.
  const model::Scenario s = scenario("crossing-radio-600");
  SwarmOptions options;
  options.max_steps = 60;
  const SwarmLog log = run_swarm_mission(s, options);
  const auto r = results_of(s, log);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_separation_m, s.safety.d_min - 1.0);
  // The case needs the fallback; each time its plan missed a split row
  // somewhere in the horizon it was counted (the flown steps stayed apart).
  EXPECT_GT(log.elastic_fallbacks, 0);
  EXPECT_LE(log.split_shortfalls, log.elastic_fallbacks + log.link_fallbacks);
}

TEST(Swarm, RunsAreIdenticalWhateverTheThreadCount) {
  const model::Scenario s = scenario("paper-radio-1700");
  SwarmOptions options;
  options.max_steps = 15;
  options.threads = 1;
  const SwarmLog a = run_swarm_mission(s, options);
  options.threads = 3;
  const SwarmLog b = run_swarm_mission(s, options);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].p, b.trajectory[i].p) << "row " << i;
    EXPECT_EQ(a.trajectory[i].v, b.trajectory[i].v) << "row " << i;
  }
}

TEST(Swarm, FaultsAreFlownAsTheGroundStationAppliesThem) {
  model::Scenario s = scenario("paper-six-uav");
  s.faults.push_back({5.0, "kill_uav", {3}});
  s.faults.push_back({3.0, "cut_link", {1, 2}});
  s.faults.push_back({8.0, "restore_link", {1, 2}});
  SwarmOptions options;
  options.max_steps = 12;
  const SwarmLog log = run_swarm_mission(s, options);
  for (const auto& row : log.trajectory)
    if (row.id == 3) {
      EXPECT_LT(row.t, 5.0) << "UAV 3 flew after its kill";
    }
  int rows_of_3 = 0;
  for (const auto& row : log.trajectory) rows_of_3 += row.id == 3;
  EXPECT_EQ(rows_of_3, 5);
  for (const auto& l : log.links) {
    const bool cut = l.t >= 3.0 && l.t < 8.0;
    if (cut) {
      EXPECT_FALSE((l.id == 1 && l.neighbour == 2) || (l.id == 2 && l.neighbour == 1)) << "t " << l.t;
    }
    if (l.t >= 5.0) {
      EXPECT_NE(l.neighbour, 3);
    }
  }
  bool heard_after_restore = false;
  for (const auto& l : log.links) heard_after_restore |= l.t >= 8.0 && l.id == 1 && l.neighbour == 2;
  EXPECT_TRUE(heard_after_restore);
}

}  // namespace
}  // namespace formation::planning
