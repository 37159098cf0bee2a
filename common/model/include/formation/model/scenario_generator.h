#pragma once
// Scenarios of any size for benchmarks and tests: N UAVs in a lattice
// behind the virtual leader, flying the paper scenario's threat field
// (two radars, two missile sites, two mountains). One radar jammer per
// radar and one missile jammer per site while N allows, the rest
// reconnaissance. The text is in the scenario schema (docs/model.md) and
// loads with load_scenario.

#include <string>
#include "formation/model/scenario_file.h"

namespace formation::model {

struct GeneratorOptions {
  int uavs = 6;             // N, at least 1
  double duration = 200;    // [s]
  double spacing = 400;     // lattice pitch [m], well above d_min
  double comm_range = 10000;
};

// Throws std::invalid_argument when the options cannot make a valid scenario.
std::string generate_scenario_yaml(const GeneratorOptions& options);

}  // namespace formation::model
