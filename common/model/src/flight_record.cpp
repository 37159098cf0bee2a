#include "formation/model/flight_record.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "formation/model/limits.h"
#include "formation/model/metrics.h"

namespace formation::model {

namespace {

nlohmann::json point_json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json threat_json(const Threat& t) {
  nlohmann::json j = {{"id", t.id}, {"type", to_string(t.kind)}, {"appear_at", t.appear_at}};
  j["disappear_at"] = t.disappear_at >= 1e299 ? nlohmann::json(nullptr) : nlohmann::json(t.disappear_at);
  if (t.kind == ThreatKind::kMountain) {
    j["center"] = {t.center.x(), t.center.y()};
    j["radius"] = t.radius;
    j["sides"] = t.sides;
    j["rotation_deg"] = t.rotation_deg;
    j["height"] = t.height;
  } else {
    j["position"] = point_json(t.position);
    j["range"] = t.range;
    if (t.kind == ThreatKind::kRadar) j["jammed_range"] = t.jammed_range;
    else j["aperture_deg"] = t.aperture_deg;
  }
  return j;
}

// Every field a threat of its kind has, or a runtime_error naming it.
Threat threat_of(const nlohmann::json& j, const std::string& where) {
  const auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw std::runtime_error(where + "." + key + ": expected a number");
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) throw std::runtime_error(where + "." + key + ": not finite");
    return v;
  };
  const auto vector = [&](const char* key, size_t n) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != n)
      throw std::runtime_error(where + "." + key + ": expected " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (const auto& x : j[key]) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw std::runtime_error(where + "." + key + ": expected " + std::to_string(n) + " numbers");
      v.push_back(x.get<double>());
    }
    return v;
  };
  if (!j.is_object()) throw std::runtime_error(where + ": expected an object");
  Threat t;
  if (!j.contains("id") || !j["id"].is_string()) throw std::runtime_error(where + ".id: expected a string");
  t.id = j["id"].get<std::string>();
  if (!j.contains("type") || !j["type"].is_string() || !threat_kind_from_string(j["type"].get<std::string>()))
    throw std::runtime_error(where + ".type: expected radar, missile or mountain");
  t.kind = *threat_kind_from_string(j["type"].get<std::string>());
  t.appear_at = number("appear_at");
  t.disappear_at = j.contains("disappear_at") && j["disappear_at"].is_null() ? 1e300 : number("disappear_at");
  if (t.kind == ThreatKind::kMountain) {
    const auto c = vector("center", 2);
    t.center = {c[0], c[1]};
    t.radius = number("radius");
    t.rotation_deg = number("rotation_deg");
    t.height = number("height");
    const double sides = number("sides");
    if (sides != std::floor(sides) || sides < 3 || sides > 64)
      throw std::runtime_error(where + ".sides: expected a whole number of sides");
    t.sides = static_cast<int>(sides);
  } else {
    const auto p = vector("position", 3);
    t.position = {p[0], p[1], p[2]};
    t.range = number("range");
    if (t.kind == ThreatKind::kRadar) t.jammed_range = number("jammed_range");
    else t.aperture_deg = number("aperture_deg");
  }
  if (const auto refusal = limits::check_threat(t))
    throw std::runtime_error(where + "." + refusal->field + ": " + refusal->what);
  return t;
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_scenario_copy(const std::string& out_dir, const std::string& scenario_text) {
  write_text_atomically((std::filesystem::path(out_dir) / "scenario.yaml").string(), scenario_text);
}

void write_threat_timeline(const std::string& path, const ScenarioTimeline& timeline) {
  nlohmann::json versions = nlohmann::json::array();
  bool first = true;
  for (const auto& [from, version] : timeline.versions()) {
    nlohmann::json threats = nlohmann::json::array();
    for (const auto& t : version.threats) threats.push_back(threat_json(t));
    versions.push_back({{"from_t", first ? nlohmann::json(nullptr) : nlohmann::json(from)}, {"threats", threats}});
    first = false;
  }
  write_text_atomically(path, nlohmann::json({{"versions", versions}}).dump(1) + "\n");
}

ScenarioTimeline read_threat_timeline(const std::string& path, const Scenario& initial) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("versions") || !j["versions"].is_array() || j["versions"].empty())
    throw std::runtime_error(path + ": expected {\"versions\": [...]} with at least the initial version");
  ScenarioTimeline timeline(initial);
  double latest = -1e300;
  for (size_t k = 0; k < j["versions"].size(); ++k) {
    const auto& v = j["versions"][k];
    const std::string where = path + ": versions[" + std::to_string(k) + "]";
    if (!v.is_object() || !v.contains("threats") || !v["threats"].is_array())
      throw std::runtime_error(where + ": expected an object with a threats list");
    Scenario version = initial;
    version.threats.clear();
    for (size_t i = 0; i < v["threats"].size(); ++i)
      version.threats.push_back(threat_of(v["threats"][i], where + ".threats[" + std::to_string(i) + "]"));
    if (k == 0) {
      timeline = ScenarioTimeline(version);
      continue;
    }
    if (!v.contains("from_t") || !v["from_t"].is_number() || !std::isfinite(v["from_t"].get<double>()))
      throw std::runtime_error(where + ".from_t: expected a time [s]");
    const double from = v["from_t"].get<double>();
    if (from < latest) throw std::runtime_error(where + ".from_t: before the previous version's");
    latest = from;
    timeline.change_at(from, version);
  }
  return timeline;
}

void write_solver_csv(const std::string& path, const std::vector<double>& solve_ms) {
  std::ostringstream out;
  out << "solve_ms\n";
  for (double v : solve_ms) out << v << "\n";
  write_text_atomically(path, out.str());
}

std::vector<double> read_solver_csv(const std::string& path) {
  std::istringstream in(read_text_file(path));
  std::string line;
  if (!std::getline(in, line) || line != "solve_ms") throw std::runtime_error(path + ": expected the header 'solve_ms'");
  std::vector<double> out;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(line, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != line.size() || !std::isfinite(v) || v < 0)
      throw std::runtime_error(path + ": line " + std::to_string(number) + ": expected a solve time [ms], got '" +
                               line + "'");
    out.push_back(v);
  }
  return out;
}

}  // namespace formation::model
