#pragma once
// The scenario reader's vocabulary (scenario_file.cpp): the schema's key
// table, the Reader that walks a YAML document and names the key path of
// every error, and the checks of one value (positive, a length, a weight,
// a probability). Private to the model library.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "formation/model/scenario_file.h"

namespace formation::model::scenario_reading {

// "file: key.path: what": the one form of every scenario error and warning.
inline std::string format_error(const std::string& file, const std::string& key, const std::string& what) {
  std::string out = file.empty() ? std::string("<scenario>") : file;
  if (!key.empty()) out += ": " + key;
  return out + ": " + what;
}

// Every key of the schema, by section: the parser refuses any other, and
// docs/scenario-schema.md documents exactly these (tests/model/schema_test.cpp).
// A section is a map path with [] for a list's entries; a threat's keys
// depend on its type.
inline const std::map<std::string, std::vector<std::string>>& schema_sections() {
  static const std::map<std::string, std::vector<std::string>> sections = {
      {"uavs[]", {"id", "role", "position", "heading_deg", "speed", "slot", "target", "weight", "aperture_deg", "jamming_range", "standoff"}},
      {"threats[]", {"id", "type", "position", "range", "jammed_range", "aperture_deg", "center", "radius", "sides",
                     "height", "rotation_deg", "appear_at", "disappear_at"}},
      {"threats[radar]", {"id", "type", "position", "range", "jammed_range", "appear_at", "disappear_at"}},
      {"threats[missile]", {"id", "type", "position", "range", "aperture_deg", "appear_at", "disappear_at"}},
      {"threats[mountain]", {"id", "type", "center", "radius", "sides", "height", "rotation_deg", "appear_at", "disappear_at"}},
      {"", {"name", "time", "limits", "safety", "solver", "energy", "weights", "leader", "uavs", "threats", "faults", "links",
            "origin", "model"}},
      {"model", {"shield"}},
      {"origin", {"latitude_deg", "longitude_deg", "altitude_m"}},
      {"time", {"dt", "duration", "horizon"}},
      {"limits", {"v_min", "v_max", "dv_max", "yaw_rate_max_deg", "climb_rate_max"}},
      {"safety", {"d_min", "comm_range", "link_margin", "terrain_clearance", "terrain_buffer"}},
      {"solver", {"max_iter", "tol"}},
      {"energy", {"c1", "c2"}},
      {"weights", {"tracking", "speed", "turn", "climb", "missile_exposure", "threat_violation", "energy"}},
      {"leader", {"position", "velocity", "waypoints"}},
      {"faults[]", {"at", "kind", "uavs", "loss"}},
      {"links", {"loss", "seed", "pairs"}},
      {"links.pairs[]", {"uavs", "loss"}},
  };
  return sections;
}

// Reads typed values out of a YAML map and reports problems with the full
// key path ("uavs[2].position").
class Reader {
 public:
  Reader(std::string file, std::vector<std::string>* warnings)
      : file_(std::move(file)), warnings_(warnings) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ScenarioError(file_, path, what);
  }

  void expect_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(path, "expected a map of keys");
  }

  // A key this schema does not have is an error naming its path, with the
  // nearest known key when one is close (a typo of a safety limit must
  // never fly on its default).
  void note_unknown(const YAML::Node& node, const std::string& path, const char* section) const {
    if (!node.IsMap()) return;
    const std::vector<std::string>& known = schema_sections().at(section);
    for (const auto& kv : node) {
      // (a key written as a list or a map, "[a]: 1", is no key of ours)
      if (!kv.first.IsScalar()) fail(path.empty() ? "(top level)" : path, "a key must be a plain name");
      const std::string key = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      std::string nearest;
      size_t best = std::max<size_t>(2, key.size() / 3) + 1;
      for (const std::string& k : known)
        if (const size_t d = edit_distance(key, k); d < best) best = d, nearest = k;
      fail(join(path, key), "unknown key" + (nearest.empty() ? std::string() : "; did you mean '" + nearest + "'?"));
    }
  }

  // Edit distance with insertions, deletions, substitutions and swaps of
  // two neighbouring letters (optimal string alignment): "v_mxa" is one
  // slip from "v_max", two from "v_min".
  static size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
      for (size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(path, "expected a number");
    double value = 0;
    const std::string text = node.Scalar();
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "expected a number, got '" + text + "'");
    }
    if (!std::isfinite(value)) fail(path, "must be finite, got '" + text + "'");
    return value;
  }

  double number(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node node = map[key];
    if (!node) fail(join(path, key), "missing key");
    return number(node, join(path, key));
  }

  double number_or(const YAML::Node& map, const std::string& path, const char* key,
                   double fallback) const {
    const YAML::Node node = map[key];
    if (!node || node.IsNull()) return fallback;
    return number(node, join(path, key));
  }

  int integer(const YAML::Node& node, const std::string& path) const {
    const double value = number(node, path);
    if (value != std::floor(value) || std::abs(value) > 1e9) fail(path, "expected an integer");
    return static_cast<int>(value);
  }

  std::string text(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node node = map[key];
    if (!node) fail(join(path, key), "missing key");
    if (!node.IsScalar()) fail(join(path, key), "expected a string");
    return node.Scalar();
  }

  Eigen::VectorXd vector(const YAML::Node& map, const std::string& path, const char* key,
                         int size) const {
    const YAML::Node node = map[key];
    const std::string p = join(path, key);
    if (!node) fail(p, "missing key");
    return vector(node, p, size);
  }

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& p, int size) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != size)
      fail(p, "expected a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = number(node[i], p + "[" + std::to_string(i) + "]");
    return v;
  }

  const std::string& file() const { return file_; }
  void warn(const std::string& path, const std::string& what) const {
    if (warnings_) warnings_->push_back(format_error(file_, path, what));
  }

 private:
  std::string file_;
  std::vector<std::string>* warnings_;
};

inline void positive(const Reader& r, double value, const std::string& path) {
  if (!(value > 0)) r.fail(path, "must be positive, got " + std::to_string(value));
}
inline void non_negative(const Reader& r, double value, const std::string& path) {
  if (value < 0) r.fail(path, "must not be negative, got " + std::to_string(value));
}
// A point of the frame, within the limits of model/limits.h.
inline Eigen::Vector3d point(const Reader& r, const Eigen::Vector3d& p, const std::string& path) {
  if (const auto refusal = limits::check_point(p)) r.fail(path + refusal->field, refusal->what);
  return p;
}
// A length of the frame ([m]): positive (or not negative) and not beyond it.
inline void length(const Reader& r, double value, const std::string& path, bool zero_ok = false) {
  if (zero_ok) non_negative(r, value, path);
  else positive(r, value, path);
  if (value > limits::kLengthM)
    r.fail(path, "must be at most " + std::to_string(limits::kLengthM) + " m, got " + std::to_string(value));
}
inline void weight(const Reader& r, double value, const std::string& path, bool zero_ok) {
  if (zero_ok) non_negative(r, value, path);
  else positive(r, value, path);
  if (value > limits::kWeightMax)
    r.fail(path, "must be at most " + std::to_string(limits::kWeightMax) + " (the solver's precision), got " +
                     std::to_string(value));
}
inline double probability(const Reader& r, double value, const std::string& path) {
  if (!(value >= 0 && value <= 1)) r.fail(path, "a loss probability must be in [0, 1], got " + std::to_string(value));
  return value;
}

}  // namespace formation::model::scenario_reading
