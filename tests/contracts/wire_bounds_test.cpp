// The DDS types' bounds as input limits (model/wire_bounds.h): every bound
// of idl/formation.idl has a rule that keeps inputs inside it, and a value
// past an input bound gets the one refusal text at each entry (the file in
// both programs, --check, the operator's add, a DDS sample's check). What
// the station publishes stays inside its bound.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "formation/dds/conversions.h"
#include "program_output.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"
#include "formation/model/wire_bounds.h"
#include "formationPubSubTypes.h"
#include "operator_commands.h"

namespace {

namespace fs = std::filesystem;
namespace model = formation::model;
namespace wire = formation::model::wire;
using formation::ground_station::OperatorCommandError;
using formation::ground_station::parse_operator_command;

using formation::test::output_of;

const char* kHead = R"(name: bounds
time: {dt: 1.0, duration: 5, horizon: 5}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2}
safety: {d_min: 40, comm_range: 10000}
leader: {position: [0, 0, 2000], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000], speed: 40}
)";

// "r<k>" (built so: GCC 12 warns falsely of overlapping copies in "r" + to_string(k)).
std::string rid(int k) {
  std::string id = std::to_string(k);
  id.insert(0, 1, 'r');
  return id;
}

std::string radar(const std::string& id, int k) {
  return "{id: " + id + ", type: radar, position: [" + std::to_string(50000 + 100 * k) + ", 50000, 0], range: 1000}";
}

// A scenario file with these threats, and what `ground_station --check` and
// formation_reference say of it.
struct Verdicts {
  int check_code = 0, reference_code = 0;
  std::string check, reference;
};
Verdicts verdicts_of(const std::vector<std::string>& threats) {
  std::string text = kHead;
  if (!threats.empty()) text += "threats:\n";
  for (const auto& t : threats) text += "  - " + t + "\n";
  const fs::path dir = fs::temp_directory_path() / ("wire-bounds-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << text;
  Verdicts v;
  v.check = output_of(std::string(FORMATION_GROUND_STATION_BIN) + " --scenario " + file.string() + " --out " +
                          (dir / "out").string() + " --check",
                      &v.check_code);
  v.reference = output_of(std::string(FORMATION_REFERENCE_BIN) + " --scenario " + file.string() + " --out " +
                              (dir / "out").string() + " --steps 1",
                          &v.reference_code);
  fs::remove_all(dir);
  return v;
}

TEST(WireBounds, EveryBoundOfTheIdlIsKeptByARule) {
  std::ifstream in(FORMATION_IDL_FILE);
  ASSERT_TRUE(in) << FORMATION_IDL_FILE;
  std::set<std::tuple<std::string, std::string, std::size_t>> idl, listed;
  std::string line, type;
  const std::regex opens(R"(^\s*struct\s+(\w+)\s*\{)");
  const std::regex bounded(R"(^\s*(?:@key\s+)?(?:string<(\d+)>|sequence<\s*[\w:]+\s*,\s*(\d+)\s*>)\s+(\w+)\s*;)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, opens)) type = m[1];
    if (std::regex_search(line, m, bounded))
      idl.insert({type, m[3], std::stoul(m[1].matched ? m[1].str() : m[2].str())});
    EXPECT_EQ(line.find("string "), std::string::npos) << "an unbounded string: " << line;
    EXPECT_FALSE(std::regex_search(line, std::regex(R"(sequence<\s*[\w:]+\s*>)"))) << "an unbounded sequence: " << line;
  }
  EXPECT_GE(idl.size(), 10u) << "the IDL was not read";
  for (const auto& b : wire::kBounds) listed.insert({b.type, b.field, b.bound});
  EXPECT_EQ(idl, listed) << "idl/formation.idl and model::wire::kBounds list different bounds";
}

TEST(WireBounds, AThreatIdPastItsBoundGetsOneRefusalAtEveryEntry) {
  const std::string id(65, 'r');
  const std::string text = "has 65 characters; the wire carries at most 64 (Threat.id, idl/formation.idl)";
  // The file, in both programs.
  const Verdicts v = verdicts_of({radar(id, 0)});
  EXPECT_EQ(v.check_code, 2) << v.check;
  EXPECT_NE(v.check.find("threats[0].id: '" + id.substr(0, 16) + "...' " + text), std::string::npos) << v.check;
  EXPECT_EQ(v.reference_code, 2) << v.reference;
  EXPECT_NE(v.reference.find(text), std::string::npos) << v.reference;
  // The operator's add (stdin, --commands, the dashboard: one parser).
  try {
    parse_operator_command("add " + radar(id, 0));
    ADD_FAILURE() << "add accepted a 65-character id";
  } catch (const OperatorCommandError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
  // A DDS sample: its type holds 64 characters at most (a longer one does
  // not deserialize), and one written from a longer id would be cut short,
  // so two ids sharing their first 64 characters would become one instance
  // on the topic. That is why the entries above refuse it.
  model::Threat t;
  t.id = id;
  t.range = 1000;
  t.jammed_range = 300;
  EXPECT_EQ(formation::dds::to_msg(t, 0.0, 0, 0, 1).id().to_string(), id.substr(0, 64));
  // 64 characters cross.
  EXPECT_EQ(verdicts_of({radar(std::string(64, 'r'), 0)}).check_code, 0);
}

TEST(WireBounds, TwoIdsThatDifferOnlyPastTheBoundExitTwoBeforeAnythingFlies) {
  const std::string prefix(64, 'x');
  const Verdicts v = verdicts_of({radar(prefix + "-alpha", 0), radar(prefix + "-beta", 1)});
  EXPECT_EQ(v.check_code, 2) << v.check;
  EXPECT_NE(v.check.find("threats[0].id"), std::string::npos) << v.check;
  EXPECT_EQ(v.reference_code, 2) << v.reference;
}

TEST(WireBounds, AThreatMapPastItsBoundExitsTwoBeforeAnythingFlies) {
  for (const int n : {257, 1000}) {
    std::vector<std::string> threats;
    for (int k = 0; k < n; ++k) threats.push_back(radar(rid(k), k));
    const Verdicts v = verdicts_of(threats);
    EXPECT_EQ(v.check_code, 2) << n << ": " << v.check;
    EXPECT_NE(v.check.find("threats: the threat map has " + std::to_string(n) + " threats; the wire carries at most 256"),
              std::string::npos)
        << v.check;
    EXPECT_EQ(v.reference_code, 2) << v.reference;
  }
  std::vector<std::string> full;
  for (int k = 0; k < 256; ++k) full.push_back(radar(rid(k), k));
  EXPECT_EQ(verdicts_of(full).check_code, 0);
}

TEST(WireBounds, AnAddToAFullMapIsRefused) {
  std::string text = kHead;
  text += "threats:\n";
  for (int k = 0; k < 256; ++k) text += "  - " + radar(rid(k), k) + "\n";
  model::Scenario s = model::parse_scenario(text, "full.yaml");
  const auto add = parse_operator_command("add " + radar("one-more", 300));
  ASSERT_TRUE(add);
  try {
    formation::ground_station::apply_operator_command(*add, 1.0, s);
    ADD_FAILURE() << "the 257th threat was added";
  } catch (const OperatorCommandError& e) {
    EXPECT_NE(std::string(e.what()).find("add: the threat map has 257 threats; the wire carries at most 256"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s.threats.size(), 256u);
  // A removed threat no UAV targets leaves the map: there is room again.
  formation::ground_station::apply_operator_command(*parse_operator_command("remove r7"), 1.0, s);
  EXPECT_EQ(s.threats.size(), 255u);
  formation::ground_station::apply_operator_command(*add, 1.0, s);
  EXPECT_EQ(s.threats.size(), 256u);
}

TEST(WireBounds, AFormationTheDdsTypesCannotCarryIsRefusedAtStart) {
  // The generator makes at most 256; one more UAV far behind makes 257.
  model::GeneratorOptions g;
  g.uavs = 256;
  g.duration = 5;
  const std::string yaml256 = model::generate_scenario_yaml(g);
  EXPECT_FALSE(wire::check_wire(model::parse_scenario(yaml256, "g256.yaml")));
  std::string yaml257 = yaml256;
  yaml257.insert(yaml257.find("threats:"),
                 "  - {id: 257, role: reconnaissance, position: [-30000, 0, 2000], heading_deg: 0, speed: 40, "
                 "slot: [-30000, 0, 0], weight: 0.001}\n");
  const model::Scenario big = model::parse_scenario(yaml257, "g257.yaml");
  ASSERT_EQ(big.uavs.size(), 257u);
  const auto refusal = wire::check_wire(big);
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->field, "uavs");
  EXPECT_NE(refusal->what.find("has 257 UAVs; the wire carries at most 256"), std::string::npos) << refusal->what;
  // Ids too long for a state's recipients list: 256 ten-digit ids.
  model::Scenario wide = big;
  wide.uavs.resize(256);
  for (int i = 0; i < 256; ++i) wide.uavs[i].id = 1000000000 + i;
  const auto listed = wire::check_wire(wide);
  ASSERT_TRUE(listed);
  EXPECT_NE(listed->what.find("has 2817 characters; the wire carries at most 2048 (UavState.recipients"),
            std::string::npos)
      << listed->what;
  // The DDS programs say it before anything starts.
  const fs::path file = fs::temp_directory_path() / ("wire-bounds-g257-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << yaml257;
  int code = 0;
  const std::string check = output_of(std::string(FORMATION_GROUND_STATION_BIN) + " --scenario " + file.string() +
                                          " --out " + file.string() + ".out --check",
                                      &code);
  EXPECT_EQ(code, 2) << check;
  EXPECT_NE(check.find("uavs: a mission of DDS processes has 257 UAVs"), std::string::npos) << check;
  fs::remove(file);
}

TEST(WireBounds, AThreatSampleOutsideAnyMapIsRefused) {
  model::Threat t;
  t.id = "x";
  t.range = 1000;
  t.jammed_range = 300;
  EXPECT_TRUE(formation::dds::from_msg(formation::dds::to_msg(t, 0.0, 1, 4, 2)).threat);
  for (const auto& [order, size] : std::vector<std::pair<int, int>>{{2, 2}, {-1, 2}, {0, 0}, {0, 257}}) {
    const auto sample = formation::dds::from_msg(formation::dds::to_msg(t, 0.0, order, 4, size));
    EXPECT_FALSE(sample.threat) << order << " of " << size;
    EXPECT_NE(sample.error.find("is not a place in a threat map of at most 256"), std::string::npos) << sample.error;
  }
}

TEST(WireBounds, TheConnectivityReportCarriesItsBoundAndCountsTheRest) {
  model::ConnectivitySample sample;
  for (int a = 1; a <= 100; ++a)
    for (int b = a + 1; b <= 100; ++b) sample.links.push_back({a, b});  // 4950 links
  const auto report = formation::dds::to_msg(7, 7.0, sample);
  EXPECT_EQ(report.edges().size(), wire::kEdges);
  EXPECT_EQ(report.links(), 4950);
  // It serializes: a report past the bound would not.
  formation::msg::ConnectivityReportPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(
      const_cast<formation::msg::ConnectivityReport*>(&report))());
  EXPECT_TRUE(type.serialize(const_cast<formation::msg::ConnectivityReport*>(&report), &payload));
}

}  // namespace
