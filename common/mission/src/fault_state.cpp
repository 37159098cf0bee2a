#include "formation/mission/fault_state.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "formation/model/metrics.h"

namespace formation::mission {

namespace {
std::string link_name(int a, int b) { return std::to_string(a) + "–" + std::to_string(b); }
std::string number(double p) {
  std::ostringstream out;
  out << p;
  return out.str();
}
}  // namespace


const char* events_csv_header() { return "t,step,source,command,outcome\n"; }

std::string events_csv_line(const MissionEvent& e) {
  std::ostringstream text;
  text << e.t << "," << e.step << "," << e.source << "," << model::csv_quoted(e.command) << ","
       << model::csv_quoted(e.outcome) << "\n";
  return text.str();
}

void write_events_csv(const std::string& path, const std::vector<MissionEvent>& events) {
  std::string text = events_csv_header();
  for (const auto& e : events) text += events_csv_line(e);
  model::write_text_atomically(path, text);
}

std::vector<MissionEvent> read_events_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  const std::string header = std::string(events_csv_header()).substr(0, std::strlen(events_csv_header()) - 1);
  if (!std::getline(in, line) || line != header)
    throw std::runtime_error(path + ": expected the header '" + header + "', got '" + line + "'");
  std::vector<MissionEvent> out;
  for (size_t number_of_line = 2; std::getline(in, line); ++number_of_line) {
    if (line.empty()) continue;
    const std::string where = path + ": line " + std::to_string(number_of_line) + ": ";
    const auto cells = model::csv_cells(line);
    if (cells.size() != 5) throw std::runtime_error(where + "expected 5 cells, got " + std::to_string(cells.size()));
    MissionEvent e;
    size_t used_t = 0, used_step = 0;
    try {
      e.t = std::stod(cells[0], &used_t);
      e.step = std::stoi(cells[1], &used_step);
    } catch (const std::exception&) {
      used_t = used_step = 0;
    }
    if (used_t != cells[0].size() || used_step != cells[1].size() || cells[0].empty() || cells[1].empty() ||
        !std::isfinite(e.t) || e.step < 0)
      throw std::runtime_error(where + "'" + cells[0] + "," + cells[1] + "' is not a time and a step");
    e.source = cells[2];
    e.command = cells[3];
    e.outcome = cells[4];
    out.push_back(std::move(e));
  }
  return out;
}

std::string describe(const model::Fault& f) {
  std::ostringstream text;
  text << "at " << f.at << " " << f.kind;
  for (int id : f.uavs) text << " " << id;
  if (f.kind == "set_loss") text << (f.uavs.empty() ? " all " : " ") << f.loss;
  return text.str();
}

FaultState::FaultState(const model::Scenario& s, bool reconfigure)
    : s_(s), reconfigure_(reconfigure), radio_(s.safety.comm_range, s.links.loss, s.links.seed),
      assignment_(initial_assignment(s)) {
  for (const auto& pair : s.links.pairs) radio_.set_loss(pair.a, pair.b, pair.loss);
}

std::string FaultState::check_uav(int id, const char* verb) const {
  if (s_.uav_index(id) < 0) return std::string(verb) + ": no UAV with id " + std::to_string(id) + " in the scenario";
  return {};
}

void FaultState::membership_changed() {
  if (!reconfigure_) return;
  std::set<int> members;
  for (const auto& uav : s_.uavs)
    if (!killed_.count(uav.id) && !lost_.count(uav.id)) members.insert(uav.id);
  assignment_ = assign(s_, members, assignment_.epoch + 1);
  changed_ = true;
}

std::string FaultState::kill(int id) {
  if (auto e = check_uav(id, "kill"); !e.empty()) return e;
  if (killed_.count(id)) return "kill: UAV " + std::to_string(id) + " is already killed";
  killed_.insert(id);
  lost_.erase(id);
  radio_.kill(id);
  membership_changed();
  return {};
}

std::string FaultState::lose(int id) {
  if (auto e = check_uav(id, "lose"); !e.empty()) return e;
  if (killed_.count(id) || lost_.count(id)) return "lose: UAV " + std::to_string(id) + " is already gone";
  lost_.insert(id);
  membership_changed();
  return {};
}

std::string FaultState::rejoin(int id) {
  if (auto e = check_uav(id, "rejoin"); !e.empty()) return e;
  if (killed_.count(id)) return "rejoin: UAV " + std::to_string(id) + " was killed by command; it does not come back";
  if (!lost_.count(id)) return "rejoin: UAV " + std::to_string(id) + " is not lost";
  lost_.erase(id);
  membership_changed();
  return {};
}

std::string FaultState::cut(int a, int b) {
  for (int id : {a, b})
    if (auto e = check_uav(id, "cut"); !e.empty()) return e;
  if (a == b) return "cut: a link needs two different UAVs";
  if (radio_.is_cut(a, b)) return "cut: the link " + link_name(a, b) + " is already cut";
  radio_.cut(a, b);
  return {};
}

std::string FaultState::restore(int a, int b) {
  for (int id : {a, b})
    if (auto e = check_uav(id, "restore"); !e.empty()) return e;
  if (!radio_.is_cut(a, b)) return "restore: the link " + link_name(a, b) + " is not cut";
  radio_.restore(a, b);
  return {};
}

std::string FaultState::set_loss(int a, int b, double p) {
  for (int id : {a, b})
    if (auto e = check_uav(id, "loss"); !e.empty()) return e;
  if (a == b) return "loss: a link needs two different UAVs";
  if (!(p >= 0 && p <= 1)) return "loss: the probability must be in [0, 1], got " + number(p);
  radio_.set_loss(a, b, p);
  return {};
}

std::string FaultState::set_loss_all(double p) {
  if (!(p >= 0 && p <= 1)) return "loss: the probability must be in [0, 1], got " + number(p);
  radio_.set_loss_all(p);
  return {};
}

std::string FaultState::apply(const model::Fault& f) {
  if (f.kind == "kill_uav") return kill(f.uavs.at(0));
  if (f.kind == "cut_link") return cut(f.uavs.at(0), f.uavs.at(1));
  if (f.kind == "restore_link") return restore(f.uavs.at(0), f.uavs.at(1));
  if (f.kind == "set_loss") return f.uavs.empty() ? set_loss_all(f.loss) : set_loss(f.uavs.at(0), f.uavs.at(1), f.loss);
  return "unknown fault '" + f.kind + "'";
}

std::optional<Assignment> FaultState::take_new_assignment() {
  if (!changed_) return std::nullopt;
  changed_ = false;
  return assignment_;
}

}  // namespace formation::mission
