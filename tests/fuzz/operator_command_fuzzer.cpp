// Fuzz target: any bytes as one operator command line, parsed and applied
// to the paper scenario with its UAVs where they start. A line that cannot
// apply is an OperatorCommandError that leaves the scenario as it was.

#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

#include "formation/model/limits.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "operator_commands.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace model = formation::model;
  namespace gs = formation::ground_station;
  static const model::Scenario paper = model::load_scenario(FORMATION_PAPER_SCENARIO);
  static const std::map<int, Eigen::Vector3d> flying = [] {
    std::map<int, Eigen::Vector3d> at;
    for (const auto& uav : paper.uavs) at[uav.id] = uav.position;
    return at;
  }();
  const std::string line(reinterpret_cast<const char*>(data), size);
  model::Scenario s = paper;
  try {
    const auto command = gs::parse_operator_command(line);
    if (!command) return 0;
    gs::apply_operator_command(*command, 10.0, s, flying);
    for (const auto& threat : s.threats)
      if (model::limits::check_threat(threat)) std::abort();  // applied, so within the rules
  } catch (const gs::OperatorCommandError&) {
    if (s.threats.size() != paper.threats.size()) std::abort();  // refused, so unchanged
  }
  return 0;
}
