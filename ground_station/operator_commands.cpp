#include "operator_commands.h"

#include "formation/model/wire_bounds.h"

#include "formation/model/limits.h"
#include "formation/model/threat_geometry.h"
#include "formation/model/scenario_file.h"

#include <cmath>
#include <map>
#include <sstream>

namespace formation::ground_station {

namespace {

// Whether a UAV of `s` names threat `id` among its targets.
bool targeted(const model::Scenario& s, const std::string& id) {
  for (const auto& uav : s.uavs)
    for (const auto& target : uav.targets)
      if (target == id) return true;
  return false;
}

}  // namespace

namespace {

[[noreturn]] void fail(const std::string& what) { throw OperatorCommandError(what); }

double number(const std::string& word, const std::string& what) {
  try {
    size_t used = 0;
    const double v = std::stod(word, &used);
    if (used != word.size() || !std::isfinite(v)) throw std::invalid_argument(word);
    return v;
  } catch (const std::exception&) {
    fail(what + ": expected a finite number, got '" + word + "'");
  }
}

int uav_id(const std::string& word, const std::string& verb) {
  double v = 0;
  try {
    size_t used = 0;
    v = std::stod(word, &used);
    if (used != word.size()) v = std::nan("");
  } catch (const std::exception&) {
    v = std::nan("");
  }
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 1e9)
    fail(verb + ": expected a UAV id (an integer), got '" + word + "'");
  return static_cast<int>(v);
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

void expect_uav(const model::Scenario& s, int id, const std::string& verb) {
  if (s.uav_index(id) < 0) fail(verb + ": no UAV with id " + std::to_string(id) + " in the scenario");
}

}  // namespace

const char* to_string(OperatorCommand::Verb verb) {
  switch (verb) {
    case OperatorCommand::Verb::kAdd: return "add";
    case OperatorCommand::Verb::kMove: return "move";
    case OperatorCommand::Verb::kRemove: return "remove";
    case OperatorCommand::Verb::kKill: return "kill";
    case OperatorCommand::Verb::kCut: return "cut";
    case OperatorCommand::Verb::kRestore: return "restore";
    case OperatorCommand::Verb::kLoss: return "loss";
  }
  return "?";
}

std::optional<OperatorCommand> parse_operator_command(const std::string& line) {
  std::string rest = line;
  if (const auto hash = rest.find('#'); hash != std::string::npos) rest.erase(hash);
  const auto first = rest.find_first_not_of(" \t\r");
  if (first == std::string::npos) return std::nullopt;
  rest = rest.substr(first);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t' || rest.back() == '\r')) rest.pop_back();

  OperatorCommand c;
  c.text = rest;
  const auto take_word = [&rest]() {
    const auto end = rest.find_first_of(" \t");
    std::string w = rest.substr(0, end);
    rest = end == std::string::npos ? "" : rest.substr(rest.find_first_not_of(" \t", end));
    return w;
  };
  std::string verb = take_word();
  if (verb == "at") {
    if (rest.empty()) fail("at: expected a time in seconds and a command");
    const double t = number(take_word(), "at");
    if (t < 0) fail("at: the time must not be negative");
    c.at = t;
    if (rest.empty()) fail("at " + std::to_string(t) + ": no command follows");
    verb = take_word();
  }
  const auto args = words(rest);
  const auto arity = [&](size_t lo, size_t hi, const char* usage) {
    if (args.size() < lo || args.size() > hi) fail(verb + ": usage: " + usage);
  };
  if (verb == "add") {
    if (rest.empty()) fail("add: usage: add {id: ID, type: radar|missile|mountain, ...}");
    try {
      c.threat = model::parse_threat(rest, "add");
    } catch (const model::ScenarioError& e) {
      fail(e.what());
    }
    c.verb = OperatorCommand::Verb::kAdd;
  } else if (verb == "move") {
    arity(3, 4, "move ID X Y [Z]");
    c.verb = OperatorCommand::Verb::kMove;
    c.threat_id = args[0];
    c.position = {number(args[1], "move X"), number(args[2], "move Y"), 0.0};
    if (args.size() == 4) {
      c.position.z() = number(args[3], "move Z");
      c.has_z = true;
    }
  } else if (verb == "remove") {
    arity(1, 1, "remove ID");
    c.verb = OperatorCommand::Verb::kRemove;
    c.threat_id = args[0];
  } else if (verb == "kill") {
    arity(1, 1, "kill UAV");
    c.verb = OperatorCommand::Verb::kKill;
    c.uavs = {uav_id(args[0], verb)};
  } else if (verb == "cut" || verb == "restore") {
    arity(2, 2, verb == "cut" ? "cut UAV UAV" : "restore UAV UAV");
    c.verb = verb == "cut" ? OperatorCommand::Verb::kCut : OperatorCommand::Verb::kRestore;
    c.uavs = {uav_id(args[0], verb), uav_id(args[1], verb)};
    if (c.uavs[0] == c.uavs[1]) fail(verb + ": a link needs two different UAVs");
  } else if (verb == "loss") {
    c.verb = OperatorCommand::Verb::kLoss;
    if (args.size() == 2 && args[0] == "all") {
      c.loss = number(args[1], "loss P");
    } else {
      arity(3, 3, "loss UAV UAV P | loss all P");
      c.uavs = {uav_id(args[0], verb), uav_id(args[1], verb)};
      if (c.uavs[0] == c.uavs[1]) fail("loss: a link needs two different UAVs");
      c.loss = number(args[2], "loss P");
    }
    if (c.loss < 0 || c.loss > 1) fail("loss: the probability must be in [0, 1], got " + args.back());
  } else {
    fail("unknown command '" + verb + "' (add, move, remove, kill, cut, restore, loss; 'at T' schedules)");
  }
  return c;
}

OperatorCommand command_of(const model::Fault& fault) {
  OperatorCommand c;
  c.at = fault.at;
  c.uavs = fault.uavs;
  c.verb = fault.kind == "kill_uav"       ? OperatorCommand::Verb::kKill
           : fault.kind == "cut_link"     ? OperatorCommand::Verb::kCut
           : fault.kind == "restore_link" ? OperatorCommand::Verb::kRestore
                                          : OperatorCommand::Verb::kLoss;
  c.loss = fault.loss;
  std::ostringstream text;
  text << "at " << fault.at << " " << to_string(c.verb);
  if (c.verb == OperatorCommand::Verb::kLoss && fault.uavs.empty()) text << " all";
  for (int id : fault.uavs) text << " " << id;
  if (c.verb == OperatorCommand::Verb::kLoss) text << " " << fault.loss;
  c.text = text.str();
  c.where = "scenario faults";
  return c;
}

void apply_operator_command(const OperatorCommand& c, double t, model::Scenario& s,
                            const std::map<int, Eigen::Vector3d>& uav_positions) {
  const std::string verb = to_string(c.verb);
  model::Scenario next = s;
  switch (c.verb) {
    case OperatorCommand::Verb::kAdd: {
      if (s.threat_index(c.threat.id) >= 0) fail("add: a threat with id '" + c.threat.id + "' exists");
      if (s.threats.size() >= model::wire::kThreats)
        fail("add: the threat map " + model::wire::past_bound(s.threats.size() + 1, "threats", model::wire::kThreatMap));
      model::Threat threat = c.threat;
      // It cannot have been there before it was announced.
      if (threat.appear_at < t) threat.appear_at = t;
      if (threat.disappear_at <= threat.appear_at) fail("add: disappear_at is not later than now");
      next.threats.push_back(threat);
      break;
    }
    case OperatorCommand::Verb::kMove:
    case OperatorCommand::Verb::kRemove: {
      const int i = s.threat_index(c.threat_id);
      if (i < 0) fail(verb + ": no threat with id '" + c.threat_id + "'");
      model::Threat& threat = next.threats[i];
      if (c.verb == OperatorCommand::Verb::kRemove) {
        if (threat.disappear_at <= t) fail("remove: '" + c.threat_id + "' is already gone");
        // A threat no UAV targets leaves the map, so that adding and
        // removing threats never fills it. A jammer's target stays in the
        // list, inactive from now on, so the target stays resolvable; so
        // does the last threat (an empty map cannot be published: its
        // listeners would keep the old one).
        if (!targeted(next, c.threat_id) && next.threats.size() > 1) {
          next.threats.erase(next.threats.begin() + i);
          s = std::move(next);
          return;
        }
        threat.disappear_at = std::max(t, threat.appear_at + 1e-9);
      } else if (threat.kind == model::ThreatKind::kMountain) {
        if (c.has_z) fail("move: a mountain moves its centre: move ID X Y");
        threat.center = c.position.head<2>();
      } else {
        threat.position.head<2>() = c.position.head<2>();
        if (c.has_z) threat.position.z() = c.position.z();
      }
      break;
    }
    case OperatorCommand::Verb::kKill:
    case OperatorCommand::Verb::kCut:
    case OperatorCommand::Verb::kRestore:
    case OperatorCommand::Verb::kLoss:
      for (int id : c.uavs) expect_uav(s, id, verb);
      return;
  }
  // parse_threat checked an added threat; a moved one is checked again by
  // the same rules (it may have left the frame). Ids stay unique and no
  // kind changes, so jammer targets stay valid. (validate_scenario is not
  // run: its start-state checks are about t = 0, not now.)
  const std::string& id = c.verb == OperatorCommand::Verb::kAdd ? c.threat.id : c.threat_id;
  const model::Threat& changed = next.threats[next.threat_index(id)];
  if (const auto refusal = model::limits::check_threat(changed))
    fail(verb + ": " + refusal->field + ": " + refusal->what);
  // Terrain that appears now around a UAV leaves it no way out: no climb
  // rate gets it out of a mountain it is already inside. Nor does terrain
  // that appears so soon around it that, by then, it can neither climb
  // above it at climb_rate_max nor leave its footprint at v_max (deep
  // inside: its inscribed circle). Terrain that appears later is the
  // planner's to avoid; if it cannot, the run's safety summary says so.
  if (changed.kind == model::ThreatKind::kMountain && changed.disappear_at > t)
    for (const auto& [uav, p] : uav_positions) {
      const double appears = std::max(t, changed.appear_at), lead = appears - t;
      const double ground = model::terrain_height(next, p.x(), p.y(), appears);
      const double climb = next.limits.climb_rate_max * lead, run = next.limits.v_max * lead;
      const double inscribed = changed.radius * std::cos(M_PI / changed.sides);
      const bool cannot_leave = (p.head<2>() - changed.center).norm() + run < inscribed;
      if (lead <= 0 && p.z() <= ground)
        fail(verb + ": mountain '" + id + "' would put UAV " + std::to_string(uav) + " inside terrain (" +
             std::to_string(ground) + " m under it at altitude " + std::to_string(p.z()) + " m)");
      if (lead > 0 && p.z() + climb <= ground && cannot_leave)
        fail(verb + ": mountain '" + id + "' appears in " + std::to_string(lead) + " s around UAV " +
           std::to_string(uav) + ", which by then can neither climb above it (" + std::to_string(ground) +
           " m; it is at " + std::to_string(p.z()) + " m and climbs " + std::to_string(climb) +
           " m) nor leave it (" + std::to_string(run) + " m at v_max)");
    }
  s = std::move(next);
}

}  // namespace formation::ground_station
