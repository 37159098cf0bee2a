// The command scheduler: the operator's lines (stdin, --commands, the
// dashboard) and the scenario's faults, applied at the step they are due,
// each with its outcome in events.csv; the threat map they change; the
// assignment epochs a change of membership starts.
#include <spdlog/spdlog.h>

#include "formation/mission/assignment.h"
#include "station.h"

namespace formation::ground_station {

namespace {
// A mission time for a message: "51 s", "40.5 s" (no trailing zeros).
std::string seconds(double t) { return fmt::format("{:g} s", t); }
}  // namespace

using formation::dds::CommandKind;

// A change of membership (a kill, a UAV lost or back): the new epoch to
// every agent, from this step on, and into the logs.
void GroundStation::announce_assignment(int step, double t, const std::string& cause) {
  const auto a = faults_.take_new_assignment();
  if (!a) return;
  command(CommandKind::kAssign, step);
  model::Scenario flown = timeline_.initial();
  mission::apply_assignment(*a, flown);
  flown_[a->epoch] = flown;
  model::Scenario next = timeline_.current();
  mission::apply_assignment(*a, next);
  timeline_.change_at(t, next);
  log_event({t, step, "reconfiguration", "epoch " + std::to_string(a->epoch) + " (" + cause + ")",
                     mission::describe(*a)});
  if (!replaying_) spdlog::info("t = {} s: epoch {} ({}): {}", t, a->epoch, cause, mission::describe(*a));
}

// Every threat of the current map, as revision `revision_`.
void GroundStation::publish_threat_map(double t) {
  const model::Scenario& s = timeline_.current();
  if (s.threats.empty()) return;
  ++revision_;
  map_samples_.clear();
  for (size_t i = 0; i < s.threats.size(); ++i)
    map_samples_.push_back(formation::dds::to_msg(s.threats[i], t, static_cast<int>(i), revision_,
                                                  static_cast<int>(s.threats.size())));
  if (!replaying_)
    for (const msg::Threat& sample : map_samples_) threats_->write(sample);
  for (const auto& threat : s.threats) was_active_[threat.id] = threat.active_at(t);
  // Threats that left the map: their instances stay on the topic (a newer
  // revision passes them over). Ending them (unregister_instance) stalled
  // the agents' threat readers in one lockstep run in five with Fast DDS
  // 2.9.1 (ThreatsAddedAndRemovedAllMissionLongNeverFillTheMap), and is not
  // needed: a removed instance keeps its last sample only.
  for (auto it = was_active_.begin(); it != was_active_.end();)
    it = s.threat_index(it->first) < 0 ? was_active_.erase(it) : std::next(it);
}

void GroundStation::send_threat_map_again() {
  for (const msg::Threat& sample : map_samples_) threats_->write(sample);
}

// A threat whose window opened or closed since the last step is
// republished so listeners see its `active` flag change.
void GroundStation::publish_threat_changes(double t) {
  const model::Scenario& s = timeline_.current();
  bool changed = false;
  for (const auto& threat : s.threats) changed = changed || was_active_[threat.id] != threat.active_at(t);
  if (changed) publish_threat_map(t);
}

void GroundStation::take_operator_lines(int step, double t) {
  // Lines typed (or piped) since the last step.
  for (auto& [where, line] : queue_->take()) {
    try {
      auto c = parse_operator_command(line);
      if (!c) continue;
      c->text = line;
      c->where = where;
      if (c->at && *c->at + 1e-9 < t) throw OperatorCommandError(
          "at " + seconds(*c->at) + ": that time has passed (now t = " + seconds(t) + ")");
      scheduled_.push_back(*c);
    } catch (const OperatorCommandError& e) {
      refuse(step, t, source_of(where), line, where + ": " + e.what());
    }
  }
}

void GroundStation::apply_command(const OperatorCommand& c, int step, double t, model::Scenario& next,
                                  const std::map<int, Eigen::Vector3d>& flying, bool& threats_changed,
                                  std::string& reconfigured_by) {
  apply_operator_command(c, t, next, flying);
  switch (c.verb) {
    case OperatorCommand::Verb::kAdd:
    case OperatorCommand::Verb::kMove:
    case OperatorCommand::Verb::kRemove:
      threats_changed = true;
      break;
    case OperatorCommand::Verb::kKill:
      refuse_unless(faults_.kill(c.uavs[0]));
      command(CommandKind::kKill, step, c.uavs);
      reconfigured_by += (reconfigured_by.empty() ? "kill " : ", kill ") + std::to_string(c.uavs[0]);
      break;
    // The agents own the radio: they drop each other's samples. The
    // station keeps the same radio to refuse what cannot apply.
    case OperatorCommand::Verb::kCut:
      refuse_unless(faults_.cut(c.uavs[0], c.uavs[1]));
      command(CommandKind::kCut, step, c.uavs);
      break;
    case OperatorCommand::Verb::kRestore:
      refuse_unless(faults_.restore(c.uavs[0], c.uavs[1]));
      command(CommandKind::kRestore, step, c.uavs);
      break;
    case OperatorCommand::Verb::kLoss:
      refuse_unless(c.uavs.empty() ? faults_.set_loss_all(c.loss) : faults_.set_loss(c.uavs[0], c.uavs[1], c.loss));
      command(CommandKind::kLoss, step, c.uavs, 0, c.loss);
      break;
  }
}

void GroundStation::apply_due_commands(int step, double t) {
  if (!replaying_) take_operator_lines(step, t);
  std::vector<OperatorCommand> later;
  model::Scenario next = timeline_.current();
  bool threats_changed = false;
  std::string reconfigured_by;
  std::map<int, Eigen::Vector3d> flying;  // where each live UAV last reported
  for (const auto& [id, m] : last_)
    if (m.alive() && !faults_.killed().count(id)) flying[id] = formation::dds::from_msg(m.position());
  for (const auto& c : scheduled_) {
    if (c.at && *c.at > t + 1e-9) {
      later.push_back(c);
      continue;
    }
    const std::string source = source_of(c.where);
    try {
      apply_command(c, step, t, next, flying, threats_changed, reconfigured_by);
      log_event({t, step, source, c.text, "applied"});
      if (!replaying_) spdlog::info("t = {} s: {}", t, c.text);
    } catch (const OperatorCommandError& e) {
      refuse(step, t, source, c.text, c.where + ": " + e.what());
    }
  }
  scheduled_ = std::move(later);
  if (threats_changed) {
    timeline_.change_at(t, next);
    publish_threat_map(t);
  }
  // UAVs lost or back while collecting the last step, then the commands'.
  for (const auto& [id, back] : membership_news_) {
    const std::string refusal = back ? faults_.rejoin(id) : faults_.lose(id);
    if (!refusal.empty()) continue;
    log_event({t, step, "ground_station", (back ? "rejoin " : "lost ") + std::to_string(id),
                       back ? "reports again" : "no report"});
    announce_assignment(step, t, (back ? "UAV " : "lost UAV ") + std::to_string(id) + (back ? " back" : ""));
  }
  membership_news_.clear();
  if (!reconfigured_by.empty()) announce_assignment(step, t, reconfigured_by);
}

// A line typed into the dashboard: queued like a line of stdin (so that
// a refusal is logged in events.csv the same way); the parser's refusal
// is also returned at once for the page.
std::string GroundStation::from_dashboard(const std::string& line) {
  std::string refusal;
  try {
    if (!parse_operator_command(line)) return "nothing to do: an empty line or a comment";
  } catch (const OperatorCommandError& e) {
    refusal = e.what();
  }
  const std::string where = "dashboard command " + std::to_string(++dashboard_commands_);
  queue_->push(line, where);
  return refusal.empty() ? "" : where + ": " + refusal;
}

// events.csv's source of a command from `where`.
std::string GroundStation::source_of(const std::string& where) {
  if (where.rfind("scenario faults", 0) == 0) return "scenario";
  return where.rfind("dashboard", 0) == 0 ? "dashboard" : "operator";
}

void GroundStation::refuse_unless(const std::string& refusal) {
  if (!refusal.empty()) throw OperatorCommandError(refusal);
}

void GroundStation::refuse(int step, double t, const std::string& source, const std::string& line, const std::string& why) {
  if (!replaying_) spdlog::warn("command refused: {}", why);
  log_event({t, step, source, line, "refused: " + why});
}

}  // namespace formation::ground_station
