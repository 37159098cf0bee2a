#include "formation/model/scenario_file.h"
#include "formation/model/wire_bounds.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "formation/model/limits.h"
#include "formation/model/threat_geometry.h"
#include "scenario_reader.h"

namespace formation::model {

ScenarioError::ScenarioError(const std::string& file, const std::string& key_path,
                             const std::string& what)
    : std::runtime_error(scenario_reading::format_error(file, key_path, what)), file_(file), key_path_(key_path) {}

namespace {

using namespace scenario_reading;

UavSpec parse_uav(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.expect_map(node, path);
  r.note_unknown(node, path, "uavs[]");
  UavSpec uav;
  if (!node["id"]) r.fail(path + ".id", "missing key");
  uav.id = r.integer(node["id"], path + ".id");
  const std::string role = r.text(node, path, "role");
  const auto parsed = role_from_string(role);
  if (!parsed)
    r.fail(path + ".role",
           "unknown role '" + role + "' (reconnaissance, radar_jammer, missile_jammer)");
  uav.role = *parsed;
  uav.position = point(r, r.vector(node, path, "position", 3), path + ".position");
  uav.heading_deg = r.number_or(node, path, "heading_deg", 0.0);
  uav.speed = r.number(node, path, "speed");
  if (node["slot"]) {
    uav.slot = r.vector(node, path, "slot", 3);
    if (!(uav.slot.cwiseAbs().maxCoeff() <= limits::kLengthM))
      r.fail(path + ".slot", "an offset must be at most " + std::to_string(limits::kLengthM) + " m");
  } else {
    uav.slot = Eigen::Vector3d::Constant(std::nan(""));  // filled from the start position
  }
  if (node["target"]) uav.targets = {r.text(node, path, "target")};
  uav.weight = r.number_or(node, path, "weight", 1.0);
  weight(r, uav.weight, path + ".weight", false);
  uav.aperture_deg = r.number_or(node, path, "aperture_deg", uav.aperture_deg);
  if (!(uav.aperture_deg > 0 && uav.aperture_deg < 180))
    r.fail(path + ".aperture_deg", "must be in (0, 180)");
  uav.jamming_range = r.number_or(node, path, "jamming_range", uav.jamming_range);
  length(r, uav.jamming_range, path + ".jamming_range");
  uav.standoff = r.number_or(node, path, "standoff", uav.standoff);
  length(r, uav.standoff, path + ".standoff", true);
  return uav;
}

Threat parse_threat(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.expect_map(node, path);
  Threat threat;
  // Which keys a threat may have depends on its type: without one, any
  // threat's key is known (a misspelt "type" is named as unknown).
  if (!node["type"]) r.note_unknown(node, path, "threats[]");
  const std::string type = r.text(node, path, "type");
  const auto kind = threat_kind_from_string(type);
  if (!kind) r.fail(path + ".type", "unknown threat type '" + type + "' (radar, missile, mountain)");
  threat.kind = *kind;
  r.note_unknown(node, path, kind == ThreatKind::kRadar     ? "threats[radar]"
                             : kind == ThreatKind::kMissile ? "threats[missile]"
                                                            : "threats[mountain]");
  threat.id = r.text(node, path, "id");
  threat.appear_at = r.number_or(node, path, "appear_at", 0.0);
  threat.disappear_at = r.number_or(node, path, "disappear_at", 1e300);
  switch (threat.kind) {
    case ThreatKind::kRadar:
      threat.position = r.vector(node, path, "position", 3);
      threat.range = r.number(node, path, "range");
      threat.jammed_range = r.number_or(node, path, "jammed_range", 0.3 * threat.range);
      break;
    case ThreatKind::kMissile:
      threat.position = r.vector(node, path, "position", 3);
      threat.range = r.number(node, path, "range");
      threat.aperture_deg = r.number_or(node, path, "aperture_deg", 10.0);
      break;
    case ThreatKind::kMountain: {
      const Eigen::VectorXd c = r.vector(node, path, "center", 2);
      threat.center = c;
      threat.radius = r.number(node, path, "radius");
      threat.sides = node["sides"] ? r.integer(node["sides"], path + ".sides") : 6;
      threat.height = r.number(node, path, "height");
      threat.rotation_deg = r.number_or(node, path, "rotation_deg", 0.0);
      break;
    }
  }
  // The rules themselves are the ones the DDS samples are held to.
  if (const auto refusal = limits::check_threat(threat)) r.fail(path + "." + refusal->field, refusal->what);
  return threat;
}

}  // namespace

Threat parse_threat(const std::string& yaml_text, const std::string& source_name,
                    std::vector<std::string>* warnings) {
  Reader r(source_name, warnings);
  YAML::Node node;
  try {
    node = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.fail("", std::string("not valid YAML: ") + e.what());
  }
  if (!node || node.IsNull()) r.fail("", "empty threat");
  try {
    return parse_threat(r, node, "threat");
  } catch (const YAML::Exception& e) {
    r.fail("", std::string("malformed YAML: ") + e.what());
  }
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        std::vector<std::string>* warnings) {
  Reader r(source_name, warnings);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.fail("", std::string("not valid YAML: ") + e.what());
  }
  if (!root || root.IsNull()) r.fail("", "empty file");
  r.expect_map(root, "(top level)");
  r.note_unknown(root, "", "");
  try {
    Scenario s;
    s.source = source_name;
    s.name = r.text(root, "", "name");

    const YAML::Node time = root["time"];
    if (!time) r.fail("time", "missing key");
    r.expect_map(time, "time");
    r.note_unknown(time, "time", "time");
    s.time.dt = r.number(time, "time", "dt");
    positive(r, s.time.dt, "time.dt");
    if (s.time.dt < limits::kStepMinS) r.fail("time.dt", "must be at least 0.01 s, got " + std::to_string(s.time.dt));
    s.time.duration = r.number(time, "time", "duration");
    positive(r, s.time.duration, "time.duration");
    if (s.time.duration < s.time.dt) r.fail("time.duration", "shorter than one step dt");
    if (s.time.duration / s.time.dt > 1e6) r.fail("time.duration", "more than 1e6 steps");
    s.time.horizon = time["horizon"] ? r.integer(time["horizon"], "time.horizon") : 20;
    if (s.time.horizon < 1 || s.time.horizon > 200) r.fail("time.horizon", "must be in [1, 200]");

    const YAML::Node limits = root["limits"];
    if (!limits) r.fail("limits", "missing key");
    r.expect_map(limits, "limits");
    r.note_unknown(limits, "limits", "limits");
    s.limits.v_min = r.number(limits, "limits", "v_min");
    s.limits.v_max = r.number(limits, "limits", "v_max");
    s.limits.dv_max = r.number(limits, "limits", "dv_max");
    s.limits.yaw_rate_max_deg = r.number(limits, "limits", "yaw_rate_max_deg");
    s.limits.climb_rate_max = r.number_or(limits, "limits", "climb_rate_max", 10.0);
    positive(r, s.limits.v_min, "limits.v_min");
    positive(r, s.limits.v_max, "limits.v_max");
    if (s.limits.v_max > limits::kSpeedMaxMps)
      r.fail("limits.v_max", "must be at most " + std::to_string(limits::kSpeedMaxMps) +
                                 " m/s (the energy model is subsonic), got " + std::to_string(s.limits.v_max));
    if (s.limits.v_min > s.limits.v_max)
      r.fail("limits.v_min", "v_min (" + std::to_string(s.limits.v_min) + ") > v_max (" +
                                 std::to_string(s.limits.v_max) + ")");
    positive(r, s.limits.dv_max, "limits.dv_max");
    positive(r, s.limits.yaw_rate_max_deg, "limits.yaw_rate_max_deg");
    positive(r, s.limits.climb_rate_max, "limits.climb_rate_max");
    if (s.limits.dv_max > s.limits.v_max) r.fail("limits.dv_max", "must not exceed v_max");
    if (s.limits.climb_rate_max > s.limits.v_max)
      r.fail("limits.climb_rate_max", "must not exceed v_max (a climb is part of the airspeed)");
    // The heading is integrated once per step: a turn above 180° in one step
    // cannot be told from a turn the other way.
    if (s.limits.yaw_rate_max_deg * s.time.dt > 180)
      r.fail("limits.yaw_rate_max_deg", "turns more than 180 degrees in one step of dt");

    const YAML::Node safety = root["safety"];
    if (!safety) r.fail("safety", "missing key");
    r.expect_map(safety, "safety");
    r.note_unknown(safety, "safety", "safety");
    s.safety.d_min = r.number(safety, "safety", "d_min");
    s.safety.comm_range = r.number(safety, "safety", "comm_range");
    s.safety.link_margin = r.number_or(safety, "safety", "link_margin", 500.0);
    s.safety.terrain_clearance = r.number_or(safety, "safety", "terrain_clearance", 100.0);
    s.safety.terrain_buffer = r.number_or(safety, "safety", "terrain_buffer", 200.0);
    length(r, s.safety.d_min, "safety.d_min");
    length(r, s.safety.comm_range, "safety.comm_range");
    // Links and separation are checked at the steps: a step must not carry
    // a UAV out of radio range of where it was.
    if (s.limits.v_max * s.time.dt > s.safety.comm_range)
      r.fail("time.dt", "a step at v_max (" + std::to_string(s.limits.v_max * s.time.dt) +
                            " m) is longer than the radio range comm_range");
    non_negative(r, s.safety.link_margin, "safety.link_margin");
    if (s.safety.link_margin >= s.safety.comm_range - s.safety.d_min)
      r.fail("safety.link_margin", "leaves no room between d_min and comm_range");
    length(r, s.safety.terrain_clearance, "safety.terrain_clearance", true);
    length(r, s.safety.terrain_buffer, "safety.terrain_buffer", true);

    if (const YAML::Node solver = root["solver"]) {
      r.expect_map(solver, "solver");
      r.note_unknown(solver, "solver", "solver");
      if (solver["max_iter"]) s.solver.max_iter = r.integer(solver["max_iter"], "solver.max_iter");
      if (s.solver.max_iter < 1 || s.solver.max_iter > 10000) r.fail("solver.max_iter", "must be in [1, 10000]");
      s.solver.tol = r.number_or(solver, "solver", "tol", s.solver.tol);
      if (!(s.solver.tol >= 1e-12 && s.solver.tol <= 1))
        r.fail("solver.tol", "must be in [1e-12, 1] (double precision of the scaled KKT residual)");
    }
    if (const YAML::Node energy = root["energy"]) {
      r.expect_map(energy, "energy");
      r.note_unknown(energy, "energy", "energy");
      s.energy.c1 = r.number_or(energy, "energy", "c1", s.energy.c1);
      s.energy.c2 = r.number_or(energy, "energy", "c2", s.energy.c2);
      non_negative(r, s.energy.c1, "energy.c1");
      non_negative(r, s.energy.c2, "energy.c2");
    }
    if (const YAML::Node w = root["weights"]) {
      r.expect_map(w, "weights");
      r.note_unknown(w, "weights", "weights");
      s.weights.tracking = r.number_or(w, "weights", "tracking", s.weights.tracking);
      s.weights.speed = r.number_or(w, "weights", "speed", s.weights.speed);
      s.weights.turn = r.number_or(w, "weights", "turn", s.weights.turn);
      s.weights.climb = r.number_or(w, "weights", "climb", s.weights.climb);
      s.weights.energy = r.number_or(w, "weights", "energy", s.weights.energy);
      s.weights.missile_exposure =
          r.number_or(w, "weights", "missile_exposure", s.weights.missile_exposure);
      s.weights.threat_violation =
          r.number_or(w, "weights", "threat_violation", s.weights.threat_violation);
      weight(r, s.weights.threat_violation, "weights.threat_violation", false);
      weight(r, s.weights.tracking, "weights.tracking", false);
      weight(r, s.weights.speed, "weights.speed", true);
      weight(r, s.weights.energy, "weights.energy", true);
      weight(r, s.weights.turn, "weights.turn", true);
      weight(r, s.weights.climb, "weights.climb", true);
      weight(r, s.weights.missile_exposure, "weights.missile_exposure", true);
    }

    if (const YAML::Node model = root["model"]) {
      r.expect_map(model, "model");
      r.note_unknown(model, "model", "model");
      if (model["shield"]) {
        const std::string shield = r.text(model, "model", "shield");
        if (shield == "frozen") s.shield = ShieldModel::kFrozen;
        else if (shield == "coupled") s.shield = ShieldModel::kCoupled;
        else r.fail("model.shield", "unknown value '" + shield + "' (frozen, coupled)");
      }
    }

    if (const YAML::Node origin = root["origin"]) {
      r.expect_map(origin, "origin");
      r.note_unknown(origin, "origin", "origin");
      GeodeticOrigin o;
      o.latitude_deg = r.number(origin, "origin", "latitude_deg");
      o.longitude_deg = r.number(origin, "origin", "longitude_deg");
      o.altitude_m = r.number_or(origin, "origin", "altitude_m", 0.0);
      if (!(o.latitude_deg >= -90 && o.latitude_deg <= 90)) r.fail("origin.latitude_deg", "must be in [-90, 90]");
      if (!(o.longitude_deg >= -180 && o.longitude_deg <= 180))
        r.fail("origin.longitude_deg", "must be in [-180, 180]");
      if (!(o.altitude_m >= -500 && o.altitude_m <= 9000)) r.fail("origin.altitude_m", "must be in [-500, 9000]");
      s.origin = o;
    }

    const YAML::Node leader = root["leader"];
    if (!leader) r.fail("leader", "missing key");
    r.expect_map(leader, "leader");
    r.note_unknown(leader, "leader", "leader");
    s.leader.position = point(r, r.vector(leader, "leader", "position", 3), "leader.position");
    s.leader.velocity = r.vector(leader, "leader", "velocity", 3);
    if (s.leader.velocity.norm() > s.limits.v_max)
      r.fail("leader.velocity", "faster than v_max: the formation could not follow");
    if (s.leader.velocity.head<2>().norm() < 1e-9)
      r.fail("leader.velocity", "needs a horizontal component (it sets the formation's heading)");
    if (const YAML::Node wp = leader["waypoints"]) {
      if (!wp.IsSequence()) r.fail("leader.waypoints", "expected a list of [x, y, z]");
      for (size_t i = 0; i < wp.size(); ++i)
        s.leader.waypoints.push_back(point(r, r.vector(wp[i], "leader.waypoints[" + std::to_string(i) + "]", 3),
                                           "leader.waypoints[" + std::to_string(i) + "]"));
    }

    const YAML::Node uavs = root["uavs"];
    if (!uavs) r.fail("uavs", "missing key");
    if (!uavs.IsSequence() || uavs.size() == 0) r.fail("uavs", "expected a non-empty list");
    if (uavs.size() > 1000) r.fail("uavs", "more than 1000 UAVs");
    for (size_t i = 0; i < uavs.size(); ++i)
      s.uavs.push_back(parse_uav(r, uavs[i], "uavs[" + std::to_string(i) + "]"));

    if (const YAML::Node threats = root["threats"]) {
      if (!threats.IsSequence() && !threats.IsNull()) r.fail("threats", "expected a list");
      if (threats.size() > wire::kThreats)
        r.fail("threats", "the threat map " + wire::past_bound(threats.size(), "threats", wire::kThreatMap));
      for (size_t i = 0; i < threats.size(); ++i)
        s.threats.push_back(parse_threat(r, threats[i], "threats[" + std::to_string(i) + "]"));
    }
    if (const YAML::Node faults = root["faults"]) {
      if (!faults.IsSequence() && !faults.IsNull()) r.fail("faults", "expected a list");
      for (size_t i = 0; i < faults.size(); ++i) {
        const std::string p = "faults[" + std::to_string(i) + "]";
        const YAML::Node f = faults[i];
        r.expect_map(f, p);
        r.note_unknown(f, p, "faults[]");
        Fault fault;
        fault.at = r.number(f, p, "at");
        fault.kind = r.text(f, p, "kind");
        non_negative(r, fault.at, p + ".at");
        if (fault.kind != "kill_uav" && fault.kind != "cut_link" && fault.kind != "restore_link" &&
            fault.kind != "set_loss")
          r.fail(p + ".kind", "unknown fault '" + fault.kind +
                                  "' (kill_uav, cut_link, restore_link, set_loss)");
        const YAML::Node ids = f["uavs"];
        if (fault.kind == "set_loss" && !ids) {
          // every link
        } else {
          if (!ids || !ids.IsSequence()) r.fail(p + ".uavs", "expected a list of UAV ids");
          for (size_t k = 0; k < ids.size(); ++k)
            fault.uavs.push_back(r.integer(ids[k], p + ".uavs[" + std::to_string(k) + "]"));
        }
        if (fault.kind == "set_loss") {
          if (!fault.uavs.empty() && fault.uavs.size() != 2)
            r.fail(p + ".uavs", "expected two UAV ids (one link) or none (every link)");
          fault.loss = probability(r, r.number(f, p, "loss"), p + ".loss");
        } else {
          const size_t want = fault.kind == "kill_uav" ? 1 : 2;
          if (fault.uavs.size() != want)
            r.fail(p + ".uavs", "expected " + std::to_string(want) + " UAV id(s)");
          if (f["loss"]) r.fail(p + ".loss", "only a set_loss fault has a loss");
        }
        if (fault.uavs.size() == 2 && fault.uavs[0] == fault.uavs[1])
          r.fail(p + ".uavs", "a link needs two different UAVs");
        s.faults.push_back(fault);
      }
    }

    if (const YAML::Node links = root["links"]) {
      r.expect_map(links, "links");
      r.note_unknown(links, "links", "links");
      s.links.loss = probability(r, r.number_or(links, "links", "loss", 0.0), "links.loss");
      const double seed = r.number_or(links, "links", "seed", 0.0);
      if (seed < 0 || seed != std::floor(seed) || seed > 9007199254740992.0)
        r.fail("links.seed", "expected a non-negative integer");
      s.links.seed = static_cast<std::uint64_t>(seed);
      if (const YAML::Node pairs = links["pairs"]) {
        if (!pairs.IsSequence()) r.fail("links.pairs", "expected a list");
        for (size_t i = 0; i < pairs.size(); ++i) {
          const std::string p = "links.pairs[" + std::to_string(i) + "]";
          r.expect_map(pairs[i], p);
          r.note_unknown(pairs[i], p, "links.pairs[]");
          const YAML::Node ids = pairs[i]["uavs"];
          if (!ids || !ids.IsSequence() || ids.size() != 2) r.fail(p + ".uavs", "expected two UAV ids");
          LinkLoss::Pair pair;
          pair.a = r.integer(ids[0], p + ".uavs[0]");
          pair.b = r.integer(ids[1], p + ".uavs[1]");
          if (pair.a == pair.b) r.fail(p + ".uavs", "a link needs two different UAVs");
          pair.loss = probability(r, r.number(pairs[i], p, "loss"), p + ".loss");
          s.links.pairs.push_back(pair);
        }
      }
    }

    // Slots default to the start offset from the leader, in its frame.
    const double h0 = s.leader.heading_at(0.0);
    for (auto& uav : s.uavs) {
      if (std::isnan(uav.slot[0])) {
        const Eigen::Vector3d d = uav.position - s.leader.position;
        uav.slot = {std::cos(h0) * d.x() + std::sin(h0) * d.y(),
                    -std::sin(h0) * d.x() + std::cos(h0) * d.y(), d.z()};
      }
    }
    // Σω = 1 (§4.1): renormalise, and say so.
    double total = 0;
    for (const auto& uav : s.uavs) total += uav.weight;
    if (std::abs(total - 1.0) > 1e-6) {
      r.warn("uavs[*].weight", "weights sum to " + std::to_string(total) +
                                   ", renormalised to 1 (the weighted sum of §4.1)");
      for (auto& uav : s.uavs) uav.weight /= total;
    }
    validate_scenario(s);
    return s;
  } catch (const YAML::Exception& e) {
    r.fail("", std::string("malformed YAML: ") + e.what());
  }
}

void validate_scenario(const Scenario& s) {
  const auto fail = [&](const std::string& path, const std::string& what) {
    throw ScenarioError(s.source, path, what);
  };
  std::set<std::string> threat_ids;
  for (size_t i = 0; i < s.threats.size(); ++i)
    if (!threat_ids.insert(s.threats[i].id).second)
      fail("threats[" + std::to_string(i) + "].id", "duplicate threat id '" + s.threats[i].id + "'");
  std::set<int> ids;
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const UavSpec& uav = s.uavs[i];
    const std::string p = "uavs[" + std::to_string(i) + "]";
    if (uav.id < 0) fail(p + ".id", "must not be negative");
    if (!ids.insert(uav.id).second) fail(p + ".id", "duplicate UAV id " + std::to_string(uav.id));
    if (uav.speed < s.limits.v_min || uav.speed > s.limits.v_max)
      fail(p + ".speed", "start speed " + std::to_string(uav.speed) + " outside [v_min, v_max]");
    if (uav.role == Role::kReconnaissance) {
      if (!uav.targets.empty()) fail(p + ".target", "a reconnaissance UAV has no target");
      continue;
    }
    if (uav.targets.empty()) fail(p + ".target", std::string("missing key (a ") + to_string(uav.role) +
                                                    " needs a target threat)");
    for (const std::string& target : uav.targets) {
      const int t = s.threat_index(target);
      if (t < 0) fail(p + ".target", "unknown threat '" + target + "'");
      const ThreatKind want =
          uav.role == Role::kRadarJammer ? ThreatKind::kRadar : ThreatKind::kMissile;
      if (s.threats[t].kind != want)
        fail(p + ".target", "'" + target + "' is a " + to_string(s.threats[t].kind) + ", a " +
                                to_string(uav.role) + " needs a " + to_string(want));
    }
  }
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const UavSpec& uav = s.uavs[i];
    const std::string p = "uavs[" + std::to_string(i) + "].position";
    const double ground = terrain_height(s, uav.position.x(), uav.position.y(), 0.0);
    if (uav.position.z() <= ground)
      fail(p, "starts inside terrain (altitude " + std::to_string(uav.position.z()) +
                  " m, terrain " + std::to_string(ground) + " m)");
    for (size_t j = 0; j < i; ++j) {
      const double d = (uav.position - s.uavs[j].position).norm();
      if (d < s.safety.d_min)
        fail(p, "starts " + std::to_string(d) + " m from UAV " + std::to_string(s.uavs[j].id) +
                    ", closer than d_min");
    }
  }
  for (size_t i = 0; i < s.faults.size(); ++i)
    for (int id : s.faults[i].uavs)
      if (s.uav_index(id) < 0)
        fail("faults[" + std::to_string(i) + "].uavs", "unknown UAV id " + std::to_string(id));
  for (size_t i = 0; i < s.links.pairs.size(); ++i)
    for (int id : {s.links.pairs[i].a, s.links.pairs[i].b})
      if (s.uav_index(id) < 0)
        fail("links.pairs[" + std::to_string(i) + "].uavs", "unknown UAV id " + std::to_string(id));
}

std::vector<std::string> scenario_keys() {
  std::vector<std::string> out;
  for (const auto& [section, keys] : schema_sections()) {
    std::string prefix = section;
    if (const auto bracket = prefix.find('['); bracket != std::string::npos && prefix.rfind("threats[", 0) == 0)
      prefix = "threats[]";  // one list; its keys by type
    for (const std::string& key : keys) {
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (std::find(out.begin(), out.end(), path) == out.end()) out.push_back(path);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Scenario load_scenario(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, warnings);
}

}  // namespace formation::model
