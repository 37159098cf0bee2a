#pragma once
// The check the equivalence and random-mission tests share; it needs
// FORMATION_REFERENCE_BIN, which only their test binary defines.
#include "mission_harness.h"

namespace formation::test {

// The transport is faithful: the processes over DDS in lockstep and the
// same planners in one process (formation_reference --policy distributed)
// write the same bytes. One test per scenario (each within the per-test
// timeout under the sanitizers). `rounds`: the round options of both runs
// (fixed 3 when empty; "--max-rounds 10": rounds that stop on a residual).
// `launch`: more options of run-local.sh alone (--agents-per-process K).
inline void expect_dds_run_matches_swarm(const fs::path& file, const std::string& rounds = "", const std::string& launch = "") {
  const std::string name =
      file.stem().string() + (rounds.empty() ? "" : "-settling") + (launch.empty() ? "" : "-shared");
  const fs::path dds = kWork / ("dds-" + name), swarm = kWork / ("swarm-" + name);
  const fs::path log = kWork / ("dds-" + name + ".log");
  // No wait may expire (a late neighbour is flown around, which the swarm
  // never needs): a generous round timeout for the sanitizer builds.
  // Both fly it to the end; a binding scenario may break a safety figure
  // (exit 3), and then both must say so alike.
  const int dds_code =
      shell(run_local(file, dds, "--round-timeout-ms 60000 " + rounds + " " + launch) + " > " + log.string() + " 2>&1");
  ASSERT_TRUE(dds_code == 0 || dds_code == 3) << name << ":\n" << file_text(log);
  fs::remove_all(swarm);
  const int swarm_code = shell(std::string(FORMATION_REFERENCE_BIN) + " --policy distributed " + rounds +
                               " --scenario " + file.string() + " --out " + swarm.string() + " > /dev/null");
  EXPECT_EQ(swarm_code, dds_code) << name;
  const std::string a = file_text(dds / "trajectory.csv"), b = file_text(swarm / "trajectory.csv");
  EXPECT_GT(a.size(), 1000u) << name;
  EXPECT_TRUE(a == b) << name << ": trajectory.csv of the DDS run and of the in-process swarm differ";
  // The planners' own counters agree too: the record the agents sent the
  // station, summed there, and the swarm's sum (wall time aside).
  const auto d = results(dds), w = results(swarm);
  ASSERT_TRUE(d.contains("planning")) << name;
  for (const auto& [key, value] : d["planning"].items()) {
    if (key == "plan_s") continue;
    EXPECT_EQ(value, w["swarm"][key]) << name << ": planning." << key;
  }
  EXPECT_EQ(d["comms"]["holds"], w["swarm"]["holds"]) << name;
  EXPECT_EQ(d["comms"]["split_shortfalls"], w["swarm"]["split_shortfalls"]) << name;
  EXPECT_EQ(d["safety"], w["safety"]) << name;
  EXPECT_EQ(d["rounds_per_step"], w["rounds_per_step"]) << name;
}

}  // namespace formation::test
