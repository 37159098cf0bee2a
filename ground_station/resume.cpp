// A ground station that takes a running real-time mission back (--resume):
// the agents fly on without a station (docs/faults.md), so its successor
// needs the mission's clock (station.json), what its predecessor logged
// (trajectory.csv and events.csv, journals flushed with every step) and
// its decisions, which it replays from the events without sending a
// sample: the same assignment epochs, radio and threat-map revisions
// follow from the same commands at the same steps. The steps flown while
// no station listened are asked of the agents, which keep every report.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "station.h"

namespace formation::ground_station {

namespace fs = std::filesystem;
using formation::dds::CommandKind;

namespace {
// A window of reports asked for this often at most before it is given up
// (a UAV lost then holds none of them).
constexpr int kAsksPerWindow = 3;
}  // namespace

std::optional<int> GroundStation::resume() {
  const fs::path out(opt_.out);
  const model::Scenario& s0 = timeline_.initial();
  const double dt = s0.time.dt;
  std::vector<model::TrajectoryRow> rows;
  std::vector<mission::MissionEvent> events;
  try {
    const StationRecord record = read_station_record((out / "station.json").string());
    if (record.mission != opt_.mission)
      throw std::runtime_error((out / "station.json").string() + ": mission " + formation::dds::to_hex(record.mission) +
                               ", not this launch's " + formation::dds::to_hex(opt_.mission) + " (--mission)");
    if (record.scenario_hash != formation::dds::mission_of_text(opt_.scenario_text))
      throw std::runtime_error((out / "station.json").string() + ": written for another scenario file than " +
                               opt_.scenario);
    epoch_ns_ = record.epoch_ns;
    trajectory_journal_.resume();
    if (fs::exists(out / "trajectory.csv")) rows = model::read_trajectory_csv((out / "trajectory.csv").string());
    event_journal_.resume();
    if (fs::exists(out / "events.csv")) events = mission::read_events_csv((out / "events.csv").string());
  } catch (const std::exception& e) {
    spdlog::error("--resume: {}", e.what());
    return std::nullopt;
  }
  epoch_ = std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(epoch_ns_)));
  const auto seconds_flown = [&] {
    return std::chrono::duration<double>(std::chrono::system_clock::now() - epoch_).count();
  };
  if (seconds_flown() >= s0.time.steps() * dt) {
    spdlog::error("--resume: the mission's {} steps ended {:.1f} s ago: nothing to take back", s0.time.steps(),
                  seconds_flown() - s0.time.steps() * dt);
    return std::nullopt;
  }
  // Every agent's state writer matched before its reports are counted on
  // (the ones killed before are among them only until the lease).
  for (const auto until = Clock::now() + std::chrono::seconds(5); Clock::now() < until && !interrupted_;) {
    bool all = true;
    for (const auto& uav : s0.uavs) all = all && !states_->writer_participants(uav.id).empty();
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // The next step to begin: the one under way is the agents' already.
  const double since = seconds_flown();
  const int at = since < 0 ? 0 : static_cast<int>(std::floor(since / dt)) + 1;
  if (at >= s0.time.steps()) {
    spdlog::error("--resume: the mission's last step began while this station joined: nothing to take back");
    return std::nullopt;
  }

  replay_decisions(events, at);
  events_ = events;
  rows_ = rows;
  for (const auto& r : rows_) logged_.insert({static_cast<int>(std::lround(r.t / dt)), r.id});
  // From the step after each UAV's last row: earlier gaps are its own
  // outages, which the station before saw and logged.
  int from = at;
  for (const auto& uav : s0.uavs) {
    if (faults_.killed().count(uav.id)) continue;
    int last = -1;
    for (const auto& [step, id] : logged_)
      if (id == uav.id) last = std::max(last, step);
    from = std::min(from, last + 1);
  }
  resumed_ = Resumption{at, from, static_cast<int>(rows_.size()), 0, 0};
  for (const int id : faults_.lost()) lost_at_[id] = Clock::now();

  // A --commands file was read by the station before: its lines that were
  // due by now are its own (applied or refused in events.csv).
  if (!opt_.commands.empty() && opt_.commands != "-") {
    for (auto& [where, line] : queue_->take()) {
      std::optional<OperatorCommand> c;
      try {
        c = parse_operator_command(line);
      } catch (const OperatorCommandError&) {
        continue;  // refused by the station before
      }
      if (c && c->at && *c->at >= at * dt) queue_->push(line, where);
    }
  }

  const double t = at * dt;
  log_event({t, at, "ground_station", "resume",
             "mission taken back at step " + std::to_string(at) + "; rows of steps " + std::to_string(from) + " to " +
                 std::to_string(at - 1) + " asked of the agents"});
  spdlog::info("taking back mission {} at step {} (t = {} s): {} rows and {} events on disk, assignment epoch {}, "
               "threat map revision {}",
               formation::dds::to_hex(opt_.mission), at, t, rows_.size(), events_.size(), faults_.assignment().epoch,
               revision_ + 1);
  // The map again as a newer revision (the agents take only a newer one),
  // the assignment in force and the clock.
  publish_threat_map(t);
  command(CommandKind::kAssign, at);
  command(CommandKind::kStart, 0, {}, epoch_ns_);
  return at;
}

void GroundStation::replay_decisions(const std::vector<mission::MissionEvent>& events, int until) {
  const double dt = timeline_.initial().time.dt;
  std::map<int, std::vector<const mission::MissionEvent*>> commands_at, membership_at;
  for (const auto& e : events) {
    if (e.outcome == "applied" && (e.source == "operator" || e.source == "dashboard")) commands_at[e.step].push_back(&e);
    if (e.source == "ground_station" && (e.command.rfind("lost ", 0) == 0 || e.command.rfind("rejoin ", 0) == 0))
      membership_at[e.step].push_back(&e);
  }
  replaying_ = true;
  publish_threat_map(0.0);
  for (int step = 0; step < until; ++step) {
    const double t = step * dt;
    for (const auto* e : commands_at[step]) {
      auto c = parse_operator_command(e->command);
      if (!c) continue;
      c->text = e->command;
      c->where = e->source == "dashboard" ? "dashboard command (replayed)" : "line (replayed)";
      c->at = t;
      scheduled_.push_back(*c);
    }
    // A UAV lost or back: judged while the step before was collected.
    for (const auto* e : membership_at[step]) {
      const bool back = e->command.rfind("rejoin ", 0) == 0;
      membership_news_.emplace_back(std::stoi(e->command.substr(back ? 7 : 5)), back);
    }
    apply_due_commands(step, t);
    publish_threat_changes(t);
  }
  replaying_ = false;
}

bool GroundStation::ask_for_missing_reports(int step) {
  const model::Scenario& s0 = timeline_.initial();
  // The report of the step before may still be on its way.
  const int last = std::min(step - 2, s0.time.steps() - 1);
  for (int first = resumed_->from_step; first <= last;) {
    bool missing = false;
    for (const auto& uav : s0.uavs)
      missing = missing || (!faults_.killed().count(uav.id) && !logged_.count({first, uav.id}));
    if (!missing) {
      ++first;
      continue;
    }
    int& asked = replay_asks_[first];
    if (asked >= kAsksPerWindow) {
      first += formation::dds::kReplayWindow;
      continue;
    }
    ++asked;
    ++resumed_->asks;
    command(CommandKind::kReplay, first);
    return true;
  }
  return false;
}

}  // namespace formation::ground_station
