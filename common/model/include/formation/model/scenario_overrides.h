#pragma once
// Changes to a scenario file's text made on a command line, for sweeps and
// ablations (deploy/paper-tables.sh): the changed text is parsed and checked
// like any file, and it is what the run keeps as its scenario.yaml, so its
// figures can be recomputed from the output directory alone.

#include <array>
#include <optional>
#include <string>
#include <vector>
#include "formation/model/scenario_file.h"

namespace formation::model {

// "section.key=value" (e.g. "weights.energy=2e-5", "safety.comm_range=1700"):
// a scalar of a top-level section, which is created if absent.
struct KeyOverride {
  std::string path, value;
};
// Throws ScenarioError (file `source`) for text without '=' or a path that
// is not section.key.
KeyOverride parse_key_override(const std::string& text, const std::string& source);

// Role weights (reconnaissance, radar jammer, missile jammer), each the
// share of its role, split equally among the UAVs of that role: the paper's
// ω_1i, ω_3i, ω_2i (§4.1) in one number per role.
using RoleWeights = std::array<double, 3>;

// The file's text with every override applied (yaml-cpp in, yaml-cpp out).
std::string apply_overrides(const std::string& yaml_text, const std::string& source,
                            const std::vector<KeyOverride>& keys, const std::optional<RoleWeights>& roles);

}  // namespace formation::model
