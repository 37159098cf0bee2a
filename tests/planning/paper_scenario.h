#pragma once
// The paper's six-UAV scenario as shipped, shared by the planning tests.

#include <string>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace formation::planning::fixtures {

inline model::Scenario paper() {
  return model::load_scenario(std::string(FORMATION_SCENARIO_DIR) + "/paper-six-uav.yaml");
}

}  // namespace formation::planning::fixtures
