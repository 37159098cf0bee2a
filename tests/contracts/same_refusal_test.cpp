// One malformed threat, four ways in: a scenario file read by
// formation_reference and by ground_station --check, an operator's `add`
// command, and a DDS sample on formation/threats. Each refuses it with the
// same text (model/limits.h is the one rule set), so whoever reads the
// message learns the same thing wherever the threat came from.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "formation/dds/conversions.h"
#include "program_output.h"
#include "formation/model/scenario.h"
#include "operator_commands.h"

namespace {

namespace fs = std::filesystem;
namespace model = formation::model;

using formation::test::output_of;

const char* kScenario = R"(name: refusals
time: {dt: 1.0, duration: 5, horizon: 5}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2}
safety: {d_min: 40, comm_range: 10000}
leader: {position: [0, 0, 2000], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000], speed: 40}
threats:
  - THREAT
)";

struct Case {
  const char* threat;  // a flow map in the scenario schema
  const char* text;    // the refusal all four must give
};

class SameRefusal : public ::testing::TestWithParam<Case> {};

TEST_P(SameRefusal, InTheFileTheCheckTheAddCommandAndADdsSample) {
  const Case& c = GetParam();
  const std::string expected = c.text;
  // 1, 2: a scenario file, read by both programs.
  std::string text = kScenario;
  text.replace(text.find("THREAT"), 6, c.threat);
  const fs::path dir = fs::temp_directory_path() / ("same-refusal-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << text;
  int code = 0;
  const std::string reference =
      output_of(std::string(FORMATION_REFERENCE_BIN) + " --scenario " + file.string() + " --out " +
                    (dir / "out").string(),
                &code);
  EXPECT_EQ(code, 2) << reference;
  EXPECT_NE(reference.find("threats[0]." + expected), std::string::npos) << reference;
  const std::string check = output_of(std::string(FORMATION_GROUND_STATION_BIN) + " --scenario " + file.string() +
                                          " --out " + (dir / "out").string() + " --check",
                                      &code);
  EXPECT_EQ(code, 2) << check;
  EXPECT_NE(check.find("threats[0]." + expected), std::string::npos) << check;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
  // 3: the operator's add command.
  try {
    formation::ground_station::parse_operator_command(std::string("add ") + c.threat);
    ADD_FAILURE() << "add accepted " << c.threat;
  } catch (const formation::ground_station::OperatorCommandError& e) {
    EXPECT_NE(std::string(e.what()).find("threat." + expected), std::string::npos) << e.what();
  }
  // 4: the same threat as a DDS sample (the parser's rules skipped: the
  // fields as they would arrive).
  model::Threat t;
  t.id = "x";
  const std::string threat = c.threat;
  const auto number = [&](const std::string& key, double fallback) {
    const auto at = threat.find(" " + key + ": ");
    return at == std::string::npos ? fallback : std::stod(threat.substr(at + key.size() + 3));
  };
  t.kind = threat.find("mountain") != std::string::npos ? model::ThreatKind::kMountain
           : threat.find("missile") != std::string::npos ? model::ThreatKind::kMissile
                                                         : model::ThreatKind::kRadar;
  t.range = number("range", 5000);
  t.jammed_range = number("jammed_range", 1000);
  t.aperture_deg = number("aperture_deg", 10);
  t.radius = number("radius", 500);
  t.sides = static_cast<int>(number("sides", 6));
  t.height = number("height", 900);
  if (const auto at = threat.find("position: ["); at != std::string::npos) {
    double x = 0, y = 0, z = 0;
    std::sscanf(threat.c_str() + at + 11, "%lf, %lf, %lf", &x, &y, &z);
    t.position = {x, y, z};
  }
  const auto sample = formation::dds::from_msg(formation::dds::to_msg(t, 0.0, 0, 0, 1));
  EXPECT_FALSE(sample.threat);
  EXPECT_NE(sample.error.find("threat 'x': " + expected), std::string::npos) << sample.error;
}

INSTANTIATE_TEST_SUITE_P(
    Threats, SameRefusal,
    ::testing::Values(
        Case{"{id: x, type: radar, position: [0, 0, 0], range: -5}", "range: must be positive, got -5"},
        Case{"{id: x, type: radar, position: [0, 0, 0], range: 5000, jammed_range: 6000}",
             "jammed_range: must not exceed range"},
        Case{"{id: x, type: radar, position: [0, 0, 1e300], range: 5000}",
             "position[2]: an altitude must be in [-500, 20000] m"},
        Case{"{id: x, type: radar, position: [5e6, 0, 0], range: 5000}", "position[0]: must be within 1e+06 m"},
        Case{"{id: x, type: radar, position: [0, 0, 0], range: 1e12}", "range: must be at most 2e+06 m, got 1e+12"},
        Case{"{id: x, type: missile, position: [0, 0, 0], range: 5000, aperture_deg: 95}",
             "aperture_deg: must be in (0, 90), got 95"},
        Case{"{id: x, type: mountain, center: [0, 0], radius: 500, height: 0}",
             "height: must be in (0, 20000] m, got 0"},
        Case{"{id: x, type: mountain, center: [0, 0], radius: 500, sides: 2, height: 900}",
             "sides: must be in [3, 64], got 2"},
        Case{"{id: x, type: mountain, center: [0, 0], radius: -1, height: 900}",
             "radius: must be positive, got -1"}),
    [](const ::testing::TestParamInfo<Case>& param_info) { return "case" + std::to_string(param_info.index); });

}  // namespace
