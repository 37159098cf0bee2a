// Fuzz target: any bytes as a scenario file. The parser must refuse what it
// cannot use with a ScenarioError, never crash, hang or leak; a scenario it
// accepts must keep the limits of model/limits.h.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "formation/model/limits.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace model = formation::model;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const model::Scenario s = model::parse_scenario(text, "fuzz");
    // Accepted: what the parser promises holds.
    for (const auto& uav : s.uavs)
      if (model::limits::check_point(uav.position) || !(uav.speed >= s.limits.v_min && uav.speed <= s.limits.v_max))
        std::abort();
    for (const auto& threat : s.threats)
      if (model::limits::check_threat(threat)) std::abort();
    if (!(s.time.dt > 0) || s.time.steps() < 1 || s.limits.v_max > model::limits::kSpeedMaxMps) std::abort();
  } catch (const model::ScenarioError&) {
  }
  return 0;
}
