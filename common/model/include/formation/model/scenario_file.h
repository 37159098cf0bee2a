#pragma once
// The scenario file (docs/scenario-schema.md): the YAML reader and its
// checks, apart from the scenario's types (scenario.h) so that the limits
// and the threat geometry it checks with (limits.h, threat_geometry.h)
// depend on the types only.

#include <stdexcept>
#include <string>
#include <vector>

#include "formation/model/scenario.h"

namespace formation::model {

// A scenario that cannot be used: names the file, the key path and what is wrong.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::string& key_path, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }

 private:
  std::string file_, key_path_;
};

// Every key path the schema has ("time.dt", "uavs[].id", "threats[].range"),
// sorted: the parser refuses any other; docs/scenario-schema.md lists them.
std::vector<std::string> scenario_keys();

// Parses and validates; throws ScenarioError, also for a key the schema
// does not have (with the nearest known key as a suggestion). Warnings
// (weights renormalised) go to `warnings` when given.
Scenario load_scenario(const std::string& path, std::vector<std::string>* warnings = nullptr);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        std::vector<std::string>* warnings = nullptr);
// One threat in the schema of a `threats:` entry, e.g. the YAML flow map
// "{id: R9, type: radar, position: [0, 0, 0], range: 5000}"; key paths in
// errors start at "threat".
Threat parse_threat(const std::string& yaml_text, const std::string& source_name,
                    std::vector<std::string>* warnings = nullptr);
// The checks load_scenario runs after parsing (physics, ids, start state).
void validate_scenario(const Scenario& scenario);

}  // namespace formation::model
