// The in-process swarm on scenarios where the couplings bind, its faults,
// and its determinism. Figures are recomputed from the flown trajectory.
#include "formation/sim/swarm.h"

#include <gtest/gtest.h>

#include <array>

#include <random>

#include "formation/planning/coupling.h"

#include "formation/model/metrics.h"
#include "formation/model/scenario_file.h"

namespace formation::sim {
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
  EXPECT_EQ(log.planning.holds, 0);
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
  EXPECT_GT(log.planning.elastic_fallbacks, 0);
  EXPECT_LE(log.planning.split_shortfalls, log.planning.elastic_fallbacks + log.planning.link_fallbacks);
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
  s.faults.push_back({5.0, "kill_uav", {3}, 0.0});
  s.faults.push_back({3.0, "cut_link", {1, 2}, 0.0});
  s.faults.push_back({8.0, "restore_link", {1, 2}, 0.0});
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

TEST(Swarm, KillingAJammerReconfiguresAndBeatsTheAblation) {
  // UAV 3 jams radar-1; at t = 20 s it is killed while the formation is in
  // radar-1's cover. The survivors take epoch 1 at once (the same step),
  // UAV 4 takes radar-1 over, and fewer UAV-steps are seen than when the
  // survivors keep their slots and targets.
  model::Scenario s = scenario("paper-six-uav");
  s.faults.push_back({20.0, "kill_uav", {3}, 0.0});
  SwarmOptions options;
  options.max_steps = 90;
  const SwarmLog log = run_swarm_mission(s, options);
  options.reconfigure = false;
  const SwarmLog ablation = run_swarm_mission(s, options);
  ASSERT_EQ(log.reconfigurations, 1);
  EXPECT_EQ(ablation.reconfigurations, 0);
  bool announced = false;
  for (const auto& e : log.events)
    if (e.source == "reconfiguration") {
      announced = true;
      EXPECT_EQ(e.step, 20);
      EXPECT_NE(e.outcome.find("4:radar-2+radar-1"), std::string::npos) << e.outcome;
    }
  EXPECT_TRUE(announced);
  for (const auto& row : log.trajectory) {
    EXPECT_FALSE(row.id == 3 && row.t >= 20.0);
    EXPECT_EQ(row.epoch, row.t >= 20.0 ? 1 : 0) << "UAV " << row.id << " at " << row.t;
    if (row.id == 4 && row.t >= 20.0) {
      EXPECT_EQ(row.targets.size(), 2u);
    }
  }
  for (const auto& row : ablation.trajectory) EXPECT_EQ(row.epoch, 0);
  const auto r = results_of(s, log), a = results_of(s, ablation);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.p_r.overall, a.p_r.overall);
  // The figures recompute from the trajectory file alone.
  const std::string path = ::testing::TempDir() + "/kill3-trajectory.csv";
  model::write_trajectory_csv(path, log.trajectory);
  const auto again = model::compute_results(s, model::read_trajectory_csv(path), log.solver, 0, "distributed");
  EXPECT_NEAR(again.p_r.overall, r.p_r.overall, 1e-12);
  EXPECT_NEAR(again.tracking_effort, r.tracking_effort, 1e-6 * std::abs(r.tracking_effort));
  EXPECT_NEAR(again.cost.total(), r.cost.total(), 1e-6 * std::abs(r.cost.total()));
  EXPECT_NEAR(again.cost.missile_exposure, r.cost.missile_exposure, 1e-6 * std::abs(r.cost.missile_exposure) + 1e-12);
  // So do the rounds per step (trajectory.csv's rounds column): three each.
  EXPECT_EQ(r.rounds_per_step.max, 3);
  EXPECT_DOUBLE_EQ(r.rounds_per_step.mean, 3.0);
  EXPECT_EQ(again.rounds_per_step.samples, r.rounds_per_step.samples);
  EXPECT_EQ(again.rounds_per_step.p99, r.rounds_per_step.p99);
}

TEST(Swarm, ThirtyPercentLossOnEveryLinkStaysSafeAndRepeats) {
  model::Scenario s = scenario("crossing");
  s.links.loss = 0.3;
  s.links.seed = 7;
  SwarmOptions options;
  options.max_steps = 50;
  const SwarmLog log = run_swarm_mission(s, options);
  const auto r = results_of(s, log);
  // What the guard keeps (docs/faults.md, "Safety under loss"): d_min.
  // (results.json counts every pair-step below d_min, 5 cm under
  // included, and the verdict says so.)
  EXPECT_GE(r.min_separation_m, s.safety.d_min);
  EXPECT_GT(log.planning.guarded, 0) << "the loss must have bitten";
  EXPECT_EQ(log.solver.failures, 0);
  const SwarmLog again = run_swarm_mission(s, options);
  ASSERT_EQ(again.trajectory.size(), log.trajectory.size());
  for (size_t i = 0; i < log.trajectory.size(); ++i) EXPECT_EQ(again.trajectory[i].p, log.trajectory[i].p);
}

// Two columns of UAVs that must swap sides, so every path crosses the other
// column's: converging-eight's geometry with the column size, the columns'
// offset and pitch, the slots' along-track shift and d_min drawn at random
// (the radio and the limits as in that file: strangers never meet).
model::Scenario random_converging_mission(std::mt19937& rng) {
  model::Scenario s = scenario("suite/converging-eight");
  std::uniform_real_distribution<double> u(0, 1);
  const int per_column = 2 + static_cast<int>(u(rng) * 3);  // 2..4
  const double offset = 400 + 300 * u(rng), pitch = 250 + 100 * u(rng), shift = -200 + 400 * u(rng);
  s.safety.d_min = 100 + 100 * u(rng);
  s.time.duration = 100;
  const model::UavSpec prototype = s.uavs.front();
  s.uavs.clear();
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < per_column; ++i) {
      model::UavSpec uav = prototype;
      uav.id = side * per_column + i + 1;
      const double y = side == 0 ? offset : -offset, x = -pitch * i;
      uav.position = {x, y, 1500};
      uav.slot = {x + (side == 0 ? 0.0 : shift), -y, 0};
      uav.weight = 1.0 / (2 * per_column);
      s.uavs.push_back(uav);
    }
  return s;
}

TEST(Swarm, RandomConvergingMissionsUnderLossKeepDMin) {
  // What holds at 10-70 % loss on every link where the UAVs that can meet
  // hear each other: d_min. Not a proof: docs/faults.md, "Where the
  // argument has a gap".
  std::mt19937 rng(777);
  int guarded = 0;
  for (int trial = 0; trial < 12; ++trial) {
    model::Scenario s = random_converging_mission(rng);
    s.links.loss = std::array{0.1, 0.3, 0.5, 0.7}[trial % 4];
    s.links.seed = rng() % 1000 + 1;
    const SwarmLog log = run_swarm_mission(s, SwarmOptions{});
    const auto r = results_of(s, log);
    EXPECT_GE(r.min_separation_m, s.safety.d_min)
        << "trial " << trial << ": " << s.uavs.size() << " UAVs, d_min " << s.safety.d_min << ", loss "
        << s.links.loss << ", seed " << s.links.seed;
    guarded += log.planning.guarded;
  }
  EXPECT_GT(guarded, 0) << "the loss must have bitten";
}

TEST(Swarm, RefusedFaultsAreLoggedAndChangeNothing) {
  model::Scenario s = scenario("paper-six-uav");
  s.faults.push_back({1.0, "restore_link", {1, 2}, 0.0});
  SwarmOptions options;
  options.max_steps = 3;
  const SwarmLog log = run_swarm_mission(s, options);
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_NE(log.events[0].outcome.find("refused: restore: the link 1–2 is not cut"), std::string::npos)
      << log.events[0].outcome;
}

}  // namespace
}  // namespace formation::sim
