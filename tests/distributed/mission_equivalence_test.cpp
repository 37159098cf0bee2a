// The agents over DDS against the same method elsewhere: within 2 % of the
// centralized reference (formation_reference), and byte for byte the
// in-process swarm's trajectory (formation_reference --policy distributed)
// on the paper mission, 12 UAVs, the fallbacks, and loss with a kill, with
// fixed rounds and with rounds that stop on a residual.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "swarm_equivalence.h"

namespace {
using namespace formation::test;
namespace fs = std::filesystem;

TEST(DistributedMission, WithinTwoPercentOfTheCentralizedReference) {
  const auto d = run_distributed("run-d");
  const fs::path ref = kWork / "reference";
  ASSERT_EQ(shell(std::string(FORMATION_REFERENCE_BIN) + " --scenario " + short_scenario().string() +
                  " --out " + ref.string() + " > /dev/null"),
            0);
  const auto c = results(ref);
  for (const char* key : {"energy_j", "tracking_effort"}) {
    const double dv = d[key].get<double>(), cv = c[key].get<double>();
    EXPECT_LE(std::abs(dv - cv), 0.02 * std::abs(cv)) << key << ": distributed " << dv << ", reference " << cv;
  }
  EXPECT_GE(c["min_separation_m"].get<double>(), 40.0);
  EXPECT_GE(d["min_separation_m"].get<double>(), 40.0);
}


TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmOnThePaperMission) {
  expect_dds_run_matches_swarm(scenario("paper-20s", 20));
}

// Rounds that stop on a residual: each agent decides from what it received,
// its last round marked so; in lockstep both transports decide alike.
TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmWithRoundsThatStopOnAResidual) {
  expect_dds_run_matches_swarm(scenario("paper-20s", 20), "--max-rounds 10");
  const auto d = results(kWork / "dds-paper-20s-settling");
  EXPECT_LT(d["rounds_per_step"]["mean"].get<double>(), 10.0);
  EXPECT_EQ(d["rounds_per_step"]["agent_steps"], 6 * 20);
}

// A shield coupled to its jammer (model.shield: coupled): every UAV's
// rounds also go to the missile jammers, which read them into their cost;
// under loss both transports still read and write the same bytes.
TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmWithTheShieldCoupled) {
  const fs::path file = scenario("paper-shield", 20, [](std::string t) {
    return std::regex_replace(t, std::regex("faults: \\[\\]"),
                              "faults: []\nlinks: {loss: 0.3, seed: 7}\nmodel: {shield: coupled}\n");
  });
  ASSERT_NE(file_text(file).find("shield: coupled"), std::string::npos);
  expect_dds_run_matches_swarm(file, "--max-rounds 10");
}

TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmWithTwelveUavs) {
  const fs::path generated = kWork / "generated-12.yaml";
  ASSERT_EQ(shell(std::string(FORMATION_BUILD_DIR) + "/tools/formation_scenario --uavs 12 --duration 10 --out " +
                  generated.string() + " > /dev/null"),
            0);
  expect_dds_run_matches_swarm(generated);
  expect_dds_run_matches_swarm(generated, "--max-rounds 10");
}

// The 600 m-radio crossing: binding rows, every fallback, strangers meeting
// (its first 25 steps hold all of its fallbacks).
TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmThroughTheFallbacks) {
  const fs::path crossing = kWork / "crossing-600.yaml";
  std::ofstream(crossing) << std::regex_replace(
      file_text(fs::path(FORMATION_PAPER_SCENARIO).parent_path() / "crossing-radio-600.yaml"),
      std::regex("duration: 120"), "duration: 25");
  expect_dds_run_matches_swarm(crossing);
  // Its strangers start beyond each other's radio: their states are not
  // sent (planning/state_scope.h), so the agents take fewer than the two
  // per step from every other UAV that broadcast would give them.
  const auto d = results(kWork / "dds-crossing-600");
  const Csv t = read_csv(kWork / "dds-crossing-600" / "trajectory.csv");
  int n = 0;
  for (const auto& row : t.rows) n += row[t.column("t")] == "0";
  EXPECT_LT(d["comms"]["state_samples_received_per_step"].get<double>(), 0.95 * 2.0 * n * (n - 1)) << n << " UAVs";
}

// Message loss on every link, a cut and a kill with its reconfiguration:
// both transports lose the same samples and take the same epoch at the
// same step, so they still write the same bytes.
TEST(DistributedMission, DdsRunMatchesTheInProcessSwarmUnderLossAndAKill) {
  const fs::path file = scenario("paper-lossy", 25, [](std::string t) {
    return std::regex_replace(t, std::regex("faults: \\[\\]"),
                              "links: {loss: 0.3, seed: 7}\n"
                              "faults:\n"
                              "  - {at: 5, kind: cut_link, uavs: [1, 2]}\n"
                              "  - {at: 10, kind: kill_uav, uavs: [3]}\n"
                              "  - {at: 15, kind: set_loss, uavs: [4, 5], loss: 0.8}\n");
  });
  ASSERT_NE(file_text(file).find("kill_uav"), std::string::npos);
  expect_dds_run_matches_swarm(file);
  expect_dds_run_matches_swarm(file, "--max-rounds 10");
  const std::string name = file.stem().string();
  for (const fs::path& dir : {kWork / ("dds-" + name), kWork / ("swarm-" + name)}) {
    const Csv events = read_csv(dir / "events.csv");
    int reconfigurations = 0;
    for (const auto& row : events.rows)
      if (row[events.column("source")] == "reconfiguration") {
        ++reconfigurations;
        EXPECT_EQ(row[events.column("step")], "10") << dir;
        EXPECT_NE(row[events.column("outcome")].find("4:radar-2+radar-1"), std::string::npos) << dir;
      }
    EXPECT_EQ(reconfigurations, 1) << dir;
    const Csv t = read_csv(dir / "trajectory.csv");
    for (const auto& row : t.rows)
      EXPECT_EQ(row[t.column("epoch")], std::stod(row[t.column("t")]) >= 10 ? "1" : "0") << dir;
  }
}

// Agents that share a process (uav_agent --ids, one DDS participant per
// process) fly what one process per agent flies, through loss, a cut and
// the kill of one agent of a shared process: {1, 2, 3} and {4, 5, 6}, UAV 3
// killed at 10 s while 1 and 2 fly on in its process.
TEST(DistributedMission, AgentsThatShareProcessesFlyWhatTheSwarmFlies) {
  expect_dds_run_matches_swarm(scenario("paper-20s", 20), "", "--agents-per-process 3");
  const fs::path file = scenario("paper-lossy", 25, [](std::string t) {
    return std::regex_replace(t, std::regex("faults: \\[\\]"),
                              "links: {loss: 0.3, seed: 7}\n"
                              "faults:\n"
                              "  - {at: 5, kind: cut_link, uavs: [1, 2]}\n"
                              "  - {at: 10, kind: kill_uav, uavs: [3]}\n");
  });
  expect_dds_run_matches_swarm(file, "--max-rounds 10", "--agents-per-process 3");
  const std::string log = file_text(kWork / "dds-paper-lossy-settling-shared.log");
  EXPECT_NE(log.find("6 agents in 2 processes"), std::string::npos) << log;
  // Each agent logs as its own UAV.
  EXPECT_NE(log.find("[uav 3] [warning] lost by ground-station command at step 10"), std::string::npos) << log;
  const Csv t = read_csv(kWork / "dds-paper-lossy-settling-shared" / "trajectory.csv");
  int after_kill = 0;
  for (const auto& row : t.rows)
    if (std::stod(row[t.column("t")]) > 15 && (row[t.column("id")] == "1" || row[t.column("id")] == "2"))
      after_kill += row[t.column("alive")] == "1";
  EXPECT_GT(after_kill, 10) << "UAVs 1 and 2, in the killed agent's process, fly on";
}

// Eight agents in each of six processes, over UDP alone (no shared memory, no
// data sharing): every round on time, and the swarm's trajectory. The agents
// of a process write at once through one participant; with Fast DDS's fixed
// pool of send buffers its writers and the event thread, each holding what
// the other waits for, deadlocked the process (formation_qos.xml,
// "allocation"), and its neighbours' rounds came late (7 of 9 such runs) or
// it never started.
TEST(DistributedMission, EightAgentsAProcessFlyEveryRoundOnTime) {
  const fs::path file = kWork / "generated-48.yaml";
  ASSERT_EQ(shell(std::string(FORMATION_SCENARIO_BIN) + " --uavs 48 --duration 20 --out " + file.string() + " > /dev/null"), 0);
  const fs::path swarm = kWork / "swarm-generated-48", out = kWork / "dds-generated-48";
  const fs::path log = kWork / "dds-generated-48.log";
  fs::remove_all(swarm);
  ASSERT_EQ(shell(std::string(FORMATION_REFERENCE_BIN) + " --policy distributed --scenario " + file.string() +
                  " --out " + swarm.string() + " > /dev/null"),
            0);
  const int code = shell(run_local(file, out, "--agents-per-process 8 --transport udp --join-timeout-s 60") + " > " +
                         log.string() + " 2>&1");
  const std::string text = file_text(log);
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("48 agents in 6 processes"), std::string::npos) << text;
  EXPECT_EQ(text.find("missed their round"), std::string::npos) << text;
  EXPECT_EQ(text.find("not open after"), std::string::npos) << text;
  EXPECT_TRUE(file_text(out / "trajectory.csv") == file_text(swarm / "trajectory.csv"));
}

// Fault commands that cannot apply are refused with the reason, logged in
// events.csv, and change nothing; the rest apply.

// Links bind: a 2 km radio (200 m margin) on the paper mission.
TEST(DistributedMission, ShortRadioWithinTwoPercentOfTheReference) {
  const fs::path file = scenario("paper-radio-2000", 60, [](std::string t) {
    return std::regex_replace(t, std::regex("comm_range: 10000, link_margin: 500"), "comm_range: 2000, link_margin: 200");
  });
  const auto d = run_distributed("radio-2000", file);
  const fs::path ref = kWork / "reference-radio-2000";
  ASSERT_EQ(shell(std::string(FORMATION_REFERENCE_BIN) + " --scenario " + file.string() + " --out " + ref.string() +
                  " > /dev/null"),
            0);
  const auto c = results(ref);
  for (const char* key : {"energy_j", "tracking_effort"}) {
    const double dv = d[key].get<double>(), cv = c[key].get<double>();
    EXPECT_LE(std::abs(dv - cv), 0.02 * std::abs(cv)) << key << ": distributed " << dv << ", reference " << cv;
  }
  EXPECT_EQ(d["collisions"], 0);
  EXPECT_DOUBLE_EQ(d["connected_fraction"].get<double>(), 1.0);
}

}  // namespace
