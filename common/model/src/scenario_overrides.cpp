#include "formation/model/scenario_overrides.h"

#include <yaml-cpp/yaml.h>

#include <map>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace formation::model {

KeyOverride parse_key_override(const std::string& text, const std::string& source) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos) throw ScenarioError(source, text, "an override is section.key=value");
  KeyOverride o{text.substr(0, eq), text.substr(eq + 1)};
  const size_t dot = o.path.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == o.path.size() || o.path.find('.', dot + 1) != std::string::npos)
    throw ScenarioError(source, o.path, "an override names section.key (a scalar of a top-level section)");
  if (o.value.empty()) throw ScenarioError(source, o.path, "an override needs a value after '='");
  return o;
}

std::string apply_overrides(const std::string& yaml_text, const std::string& source,
                            const std::vector<KeyOverride>& keys, const std::optional<RoleWeights>& roles) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, "", std::string("not YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ScenarioError(source, "", "expected a mapping at the top level");
  for (const auto& o : keys) {
    const std::string section = o.path.substr(0, o.path.find('.')), key = o.path.substr(o.path.find('.') + 1);
    YAML::Node s = root[section];
    if (s && !s.IsMap()) throw ScenarioError(source, section, "not a mapping: cannot override " + o.path);
    // (The parser checks the key and the value like any file's.)
    root[section][key] = YAML::Load(o.value);
  }
  if (roles) {
    const YAML::Node uavs = root["uavs"];
    if (!uavs || !uavs.IsSequence()) throw ScenarioError(source, "uavs", "expected a list: cannot set role weights");
    std::map<std::string, int> count;
    for (const auto& u : uavs)
      if (u.IsMap() && u["role"]) ++count[u["role"].as<std::string>("")];
    const std::map<std::string, double> share = {
        {"reconnaissance", (*roles)[0]}, {"radar_jammer", (*roles)[1]}, {"missile_jammer", (*roles)[2]}};
    for (auto u : uavs) {
      if (!u.IsMap() || !u["role"]) continue;
      const std::string role = u["role"].as<std::string>("");
      const auto it = share.find(role);
      if (it == share.end()) continue;  // the parser names an unknown role
      u["weight"] = it->second / count[role];
    }
  }
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace formation::model
