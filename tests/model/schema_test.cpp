// The scenario schema document (docs/scenario-schema.md) and the parser
// cannot drift: the document lists exactly the keys the parser knows, a
// file with every key parses, and one typo of each key, at whatever depth,
// is refused with its path and the key it was meant to be.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace {

namespace model = formation::model;

// Every key of the schema, in a scenario that flies.
const char* kEveryKey = R"(name: every-key
time: {dt: 1.0, duration: 5, horizon: 5}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety: {d_min: 40, comm_range: 10000, link_margin: 500, terrain_clearance: 100, terrain_buffer: 200}
solver: {max_iter: 50, tol: 0.01}
energy: {c1: 9.26e-4, c2: 2250}
weights: {tracking: 1e-4, speed: 1e-4, turn: 10, climb: 1e-3, missile_exposure: 1, threat_violation: 1e4, energy: 0}
leader: {position: [0, 0, 2000], velocity: [40, 0, 0], waypoints: [[4000, 0, 2000]]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000], heading_deg: 0, speed: 40, slot: [0, 0, 0], weight: 0.4}
  - {id: 2, role: radar_jammer, position: [-500, 0, 2000], speed: 40, target: radar-1, weight: 0.3,
     aperture_deg: 30, jamming_range: 8000, standoff: 600}
  - {id: 3, role: missile_jammer, position: [-500, 500, 2000], speed: 40, target: missile-1, weight: 0.3}
threats:
  - {id: radar-1, type: radar, position: [500, 3000, 0], range: 5000, jammed_range: 1500, appear_at: 0,
     disappear_at: 100}
  - {id: missile-1, type: missile, position: [4000, 0, 0], range: 6000, aperture_deg: 10}
  - {id: ridge, type: mountain, center: [3000, 3000], radius: 500, sides: 6, height: 900, rotation_deg: 10}
faults:
  - {at: 2, kind: set_loss, uavs: [1, 2], loss: 0.1}
links: {loss: 0.05, seed: 3, pairs: [{uavs: [1, 3], loss: 0.2}]}
origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, altitude_m: 488}
model: {shield: coupled}
)";

std::vector<std::string> documented_keys() {
  std::ifstream in(FORMATION_SCHEMA_DOC);
  EXPECT_TRUE(in) << FORMATION_SCHEMA_DOC;
  std::vector<std::string> keys;
  const std::regex row(R"(^\| `([^`]+)` \|)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) keys.push_back(m[1]);
  }
  return keys;
}

// The key paths a YAML tree uses, lists written [].
void collect(const YAML::Node& node, const std::string& path, std::set<std::string>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = path.empty() ? kv.first.as<std::string>() : path + "." + kv.first.as<std::string>();
      out.insert(key);
      collect(kv.second, key, out);
    }
  } else if (node.IsSequence()) {
    for (const auto& entry : node)
      if (entry.IsMap()) collect(entry, path + "[]", out);
  }
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

// Renames the first occurrence of `parts` in `node` to `typo`; `where` gets
// its concrete path ("threats[0].positoin").
bool rename_first(YAML::Node node, const std::vector<std::string>& parts, size_t i, const std::string& typo,
                  std::string& where) {
  std::string name = parts[i];
  const bool list = name.size() > 2 && name.compare(name.size() - 2, 2, "[]") == 0;
  if (list) name.resize(name.size() - 2);
  if (!node.IsMap() || !node[name]) return false;
  const std::string prefix = where.empty() ? name : where + "." + name;
  if (i + 1 == parts.size()) {
    YAML::Node renamed(YAML::NodeType::Map);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      renamed[key == name ? typo : key] = kv.second;
    }
    node = renamed;
    where = where.empty() ? typo : where + "." + typo;
    return true;
  }
  YAML::Node child = node[name];
  if (!list) {
    where = prefix;
    return rename_first(child, parts, i + 1, typo, where);
  }
  for (size_t k = 0; k < child.size(); ++k) {
    std::string at = prefix + "[" + std::to_string(k) + "]";
    if (rename_first(child[k], parts, i + 1, typo, at)) {
      where = at;
      return true;
    }
  }
  return false;
}

// One slip of the keyboard: the last two letters swapped, or the last
// doubled when swapping changes nothing.
std::string typo_of(const std::string& key) {
  std::string t = key;
  if (t.size() > 2) std::swap(t[t.size() - 1], t[t.size() - 2]);
  if (t == key) t += key.back();
  return t;
}

TEST(ScenarioSchema, TheDocumentListsExactlyTheParsersKeys) {
  const auto documented = documented_keys();
  ASSERT_GT(documented.size(), 50u);
  const std::set<std::string> doc(documented.begin(), documented.end());
  EXPECT_EQ(doc.size(), documented.size()) << "a key is listed twice";
  const auto known = model::scenario_keys();
  const std::set<std::string> parser(known.begin(), known.end());
  for (const auto& k : parser) EXPECT_TRUE(doc.count(k)) << k << ": known to the parser, missing in the document";
  for (const auto& k : doc) EXPECT_TRUE(parser.count(k)) << k << ": in the document, unknown to the parser";
}

TEST(ScenarioSchema, AFileWithEveryKeyParses) {
  const auto s = model::parse_scenario(kEveryKey, "every-key");
  EXPECT_EQ(s.uavs.size(), 3u);
  std::set<std::string> used;
  collect(YAML::Load(kEveryKey), "", used);
  const auto known = model::scenario_keys();
  for (const auto& k : known) EXPECT_TRUE(used.count(k)) << k << ": not in the every-key file";
}

TEST(ScenarioSchema, EveryMisspeltKeyIsRefusedWithItsPath) {
  int checked = 0;
  for (const std::string& key : documented_keys()) {
    YAML::Node root = YAML::Load(kEveryKey);
    const auto parts = split(key);
    const std::string typo = typo_of(parts.back());
    std::string where;
    ASSERT_TRUE(rename_first(root, parts, 0, typo, where)) << key << ": not in the every-key file";
    YAML::Emitter text;
    text << root;
    try {
      model::parse_scenario(text.c_str(), "typo");
      ADD_FAILURE() << key << " misspelt as '" << typo << "' was accepted";
    } catch (const model::ScenarioError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("typo: " + where + ": unknown key"), std::string::npos)
          << key << " as " << typo << ": " << message;
      EXPECT_NE(message.find("did you mean '" + parts.back() + "'?"), std::string::npos)
          << key << " as " << typo << ": " << message;
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
