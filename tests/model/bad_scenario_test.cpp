// Every bad-scenario case: formation_reference exits with code
// 2, names the file, the key path and what is wrong, and writes nothing.

#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome run(const std::string& args) {
  const std::string command = std::string(FORMATION_REFERENCE_BIN) + " " + args + " 2>&1";
  Outcome out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out.output += buffer.data();
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

const char* kValid = R"(name: t
time: {dt: 1.0, duration: 5, horizon: 5}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2}
safety: {d_min: 40, comm_range: 10000}
leader: {position: [0, 0, 2000], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000], speed: 40, weight: 0.5}
  - {id: 2, role: radar_jammer, position: [-500, 0, 2000], speed: 40, target: radar-1, weight: 0.5}
threats:
  - {id: radar-1, type: radar, position: [500, 3000, 0], range: 5000, jammed_range: 1500}
  - {id: ridge, type: mountain, center: [3000, 3000], radius: 500, height: 900}
)";

struct BadCase {
  const char* name;
  const char* from;   // replaced in kValid ...
  const char* to;     // ... by this
  const char* expect; // regex the message must match
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, ExitsWithCodeTwoAndAClearMessage) {
  const BadCase& c = GetParam();
  std::string text = kValid;
  const size_t at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, std::string(c.from).size(), c.to);
  const fs::path dir = fs::temp_directory_path() / ("bad-scenario-" + std::string(c.name) + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << text;
  const fs::path out = dir / "out";
  const Outcome o = run("--scenario " + file.string() + " --out " + out.string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find(file.string()), std::string::npos) << "message must name the file: " << o.output;
  EXPECT_TRUE(std::regex_search(o.output, std::regex(c.expect))) << o.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a bad scenario";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenario,
    ::testing::Values(
        BadCase{"missing_key", "dt: 1.0, ", "", "time\\.dt: missing key"},
        BadCase{"wrong_type", "v_max: 80", "v_max: fast", "limits\\.v_max: expected a number"},
        BadCase{"nan", "d_min: 40", "d_min: .nan", "safety\\.d_min: must be finite"},
        BadCase{"inf", "duration: 5", "duration: .inf", "time\\.duration: must be finite"},
        BadCase{"negative_range", "range: 5000", "range: -5000", "threats\\[0\\]\\.range: must be positive"},
        BadCase{"vmin_above_vmax", "v_min: 15", "v_min: 90", "limits\\.v_min: v_min .* > v_max"},
        BadCase{"duplicate_id", "{id: 2, role", "{id: 1, role", "uavs\\[1\\]\\.id: duplicate UAV id 1"},
        BadCase{"unknown_target", "target: radar-1", "target: radar-9", "uavs\\[1\\]\\.target: unknown threat 'radar-9'"},
        BadCase{"target_wrong_kind", "target: radar-1", "target: ridge", "uavs\\[1\\]\\.target: 'ridge' is a mountain"},
        BadCase{"unknown_role", "role: reconnaissance", "role: bomber", "uavs\\[0\\]\\.role: unknown role 'bomber'"},
        BadCase{"inside_terrain", "[0, 0, 2000], speed", "[3000, 3000, 800], speed", "uavs\\[0\\]\\.position: starts inside terrain"},
        BadCase{"within_dmin", "[-500, 0, 2000]", "[-20, 0, 2000]", "uavs\\[1\\]\\.position: starts .* closer than d_min"},
        BadCase{"not_yaml", "name: t", "name: [unclosed", "not valid YAML"},
        BadCase{"missing_section", "safety: {d_min: 40, comm_range: 10000}\n", "", "safety: missing key"},
        // Faults and message loss (docs/faults.md).
        BadCase{"fault_unknown_uav", "threats:\n", "faults: [{at: 3, kind: kill_uav, uavs: [9]}]\nthreats:\n",
                "faults\\[0\\]\\.uavs: unknown UAV id 9"},
        BadCase{"fault_loss_above_one", "threats:\n", "faults: [{at: 3, kind: set_loss, loss: 1.5}]\nthreats:\n",
                "faults\\[0\\]\\.loss: a loss probability must be in \\[0, 1\\]"},
        BadCase{"fault_loss_one_id", "threats:\n", "faults: [{at: 3, kind: set_loss, uavs: [1], loss: 0.5}]\nthreats:\n",
                "faults\\[0\\]\\.uavs: expected two UAV ids \\(one link\\) or none"},
        BadCase{"fault_loss_on_a_kill", "threats:\n", "faults: [{at: 3, kind: kill_uav, uavs: [1], loss: 0.5}]\nthreats:\n",
                "faults\\[0\\]\\.loss: only a set_loss fault has a loss"},
        BadCase{"fault_unknown_kind", "threats:\n", "faults: [{at: 3, kind: explode, uavs: [1]}]\nthreats:\n",
                "faults\\[0\\]\\.kind: unknown fault 'explode'"},
        BadCase{"fault_before_start", "threats:\n", "faults: [{at: -1, kind: kill_uav, uavs: [1]}]\nthreats:\n",
                "faults\\[0\\]\\.at: must not be negative"},
        BadCase{"links_loss_negative", "threats:\n", "links: {loss: -0.2}\nthreats:\n",
                "links\\.loss: a loss probability must be in \\[0, 1\\]"},
        BadCase{"links_pair_unknown_uav", "threats:\n", "links: {pairs: [{uavs: [1, 7], loss: 0.2}]}\nthreats:\n",
                "links\\.pairs\\[0\\]\\.uavs: unknown UAV id 7"},
        BadCase{"links_pair_self", "threats:\n", "links: {pairs: [{uavs: [1, 1], loss: 0.2}]}\nthreats:\n",
                "links\\.pairs\\[0\\]\\.uavs: a link needs two different UAVs"},
        BadCase{"unknown_shield", "threats:\n", "model: {shield: sometimes}\nthreats:\n",
                "model\\.shield: unknown value 'sometimes' \\(frozen, coupled\\)"},
        BadCase{"shield_not_a_string", "threats:\n", "model: {shield: [coupled]}\nthreats:\n",
                "model\\.shield: expected a string"},
        // A key the schema does not have, at any depth: refused with its path
        // and the nearest known key (a typo must never fly on a default).
        BadCase{"typo_nested_limit", "yaw_rate_max_deg: 2}", "yaw_rate_max_deg: 2, climb_rate_mx: 10}",
                "limits\\.climb_rate_mx: unknown key; did you mean 'climb_rate_max'\\?"},
        BadCase{"typo_top_level", "safety:", "safty: {d_min: 40}\nsafety:",
                "safty: unknown key; did you mean 'safety'\\?"},
        BadCase{"typo_threat_key", "jammed_range: 1500}", "jammed_range: 1500, rnage: 3}",
                "threats\\[0\\]\\.rnage: unknown key; did you mean 'range'\\?"},
        BadCase{"unknown_key_far_from_any", "horizon: 5}", "horizon: 5, colour: blue}", "time\\.colour: unknown key\\s*$"},
        BadCase{"links_seed_fraction", "threats:\n", "links: {seed: 1.5}\nthreats:\n",
                "links\\.seed: expected a non-negative integer"},
        // Limits from physics and the solver (model/limits.h), not from the sample file.
        BadCase{"altitude_absurd", "[0, 0, 2000], speed", "[0, 0, 1e300], speed",
                "uavs\\[0\\]\\.position\\[2\\]: an altitude must be in \\[-500, 20000\\] m"},
        BadCase{"far_outside_the_frame", "[-500, 0, 2000]", "[-5e7, 0, 2000]",
                "uavs\\[1\\]\\.position\\[0\\]: must be within 1e\\+06 m of the origin"},
        BadCase{"vmax_absurd", "v_max: 80", "v_max: 1e300", "limits\\.v_max: must be at most 340"},
        BadCase{"dt_longer_than_radio", "comm_range: 10000", "comm_range: 70",
                "time\\.dt: a step at v_max .* longer than the radio range"},
        BadCase{"step_too_short", "dt: 1.0, duration: 5", "dt: 1e-300, duration: 1e-299",
                "time\\.dt: must be at least 0\\.01 s"},
        BadCase{"turn_wraps_in_one_step", "dt: 1.0, duration: 5", "dt: 100, duration: 1000",
                "limits\\.yaw_rate_max_deg: turns more than 180 degrees in one step"},
        BadCase{"climb_faster_than_flight", "yaw_rate_max_deg: 2}", "yaw_rate_max_deg: 2, climb_rate_max: 100}",
                "limits\\.climb_rate_max: must not exceed v_max"},
        BadCase{"weight_absurd", "weight: 0.5}", "weight: 1e30}", "uavs\\[0\\]\\.weight: must be at most"},
        BadCase{"radar_range_absurd", "range: 5000", "range: 1e12", "threats\\[0\\]\\.range: must be at most 2e\\+06 m"},
        BadCase{"mountain_above_ceiling", "height: 900", "height: 1e9", "threats\\[1\\]\\.height: must be in \\(0, 20000\\] m"},
        // Found by the scenario fuzzer: a key written as a list threw out of the parser.
        BadCase{"list_as_key", "name: t", "name: t\n? [a, b]\n: 1", "\\(top level\\): a key must be a plain name"},
        BadCase{"map_as_nested_key", "horizon: 5}", "horizon: 5, ? {x: 1} : 2}", "time: a key must be a plain name"},
        BadCase{"leader_faster_than_vmax", "velocity: [40, 0, 0]", "velocity: [400, 0, 0]",
                "leader\\.velocity: faster than v_max"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(Scenario, TerrainTallerThanTheSampleMountainsIsAccepted) {
  // Only physics limits a mountain's height: real terrain rises above 1000 m.
  std::string text = kValid;
  text.replace(text.find("height: 900"), 11, "height: 4800");
  text.replace(text.find("[0, 0, 2000], speed"), 19, "[0, 0, 6000], speed");
  text.replace(text.find("[-500, 0, 2000]"), 15, "[-500, 0, 6000]");
  const auto s = formation::model::parse_scenario(text, "tall");
  EXPECT_DOUBLE_EQ(s.threats[1].height, 4800);
}

TEST(BadCommandLine, MissingFileAndUnknownOptionExitWithCodeTwo) {
  EXPECT_EQ(run("--scenario /nonexistent/s.yaml --out /tmp/never-written").exit_code, 2);
  EXPECT_FALSE(fs::exists("/tmp/never-written"));
  EXPECT_EQ(run("--scenario x --out y --bogus").exit_code, 2);
  EXPECT_EQ(run("--scenario x --out y --policy reckless").exit_code, 2);
}

}  // namespace
