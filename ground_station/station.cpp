#include "station.h"

#include <filesystem>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "formation/log/progress.h"
#include "formation/model/communication_graph.h"
#include "formation/mission/assignment.h"
#include "formation/planning/solve_outcome.h"
#include "start_gate.h"

namespace formation::ground_station {

using formation::dds::CommandKind;

namespace {
// trajectory.csv's lines of `rows`, for the journal.
std::vector<std::string> csv_lines(const std::vector<model::TrajectoryRow>& rows) {
  std::vector<std::string> lines;
  for (const auto& r : rows) lines.push_back(model::trajectory_csv_line(r));
  return lines;
}
}  // namespace

GroundStation::GroundStation(const model::Scenario& s, const Options& opt, const std::atomic<bool>& interrupted)
    : opt_(opt), timeline_(s), interrupted_(interrupted), reports_(interrupted),
      node_("ground_station", opt.qos, opt.domain, opt.mission, opt.transport, opt.security, opt.naming),
      faults_(timeline_.initial(), opt.reconfigure),
      trajectory_journal_((std::filesystem::path(opt.out) / "trajectory.csv").string(), model::trajectory_csv_header()),
      event_journal_((std::filesystem::path(opt.out) / "events.csv").string(), mission::events_csv_header()) {
  flown_[0] = timeline_.initial();
  node_.set_minimum_deadline(3.0 * s.time.dt);
  commands_ = node_.writer(formation::dds::command_topic());
  threats_ = node_.writer(formation::dds::threat_topic());
  connectivity_ = node_.writer(formation::dds::connectivity_topic());
  tracks_ = node_.writer(formation::dds::track_topic());
  for (const auto& uav : s.uavs) uav_ids_.insert(uav.id);
  // Every UAV's states, each taken only from a writer that speaks for its UAV.
  states_ = node_.reader(formation::dds::state_topic(), [this](const msg::UavState& m) {
    if (uav_ids_.count(m.id()) && valid(m, m.id())) reports_.put(m);
    else ++rejected_;
  });
  for (const auto& f : s.faults) scheduled_.push_back(ground_station::command_of(f));
}

// A file is read at once; stdin on its own thread, so that a silent
// terminal never blocks the clock. std::getline cannot be interrupted, so
// that thread is detached and shares the queue, which outlives the station.
void GroundStation::read_commands_from(std::istream& in, bool follow) {
  if (!follow) {
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) queue_->push(line, "line " + std::to_string(number));
    return;
  }
  std::thread([queue = queue_, &in] {
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) queue->push(line, "line " + std::to_string(number));
  }).detach();
}

int GroundStation::run() {
  const model::Scenario& s0 = timeline_.initial();
  const int n = static_cast<int>(s0.uavs.size());
  if (opt_.dashboard) {
    dashboard_ = std::make_unique<Dashboard>(
        opt_.dashboard_options, dashboard_scenario(), [this](const std::string& line) { return from_dashboard(line); });
    dashboard_->publish({{"step", -1}});
    // The secret is printed only when the station made it: an operator's
    // own token is theirs to keep out of the log.
    if (opt_.dashboard_options.token.empty()) spdlog::info("dashboard {}", dashboard_->page_url());
    else spdlog::info("dashboard {} (the token given with --dashboard-token is required)", dashboard_->url());
  }
  start_foxglove();
  spdlog::info("mission {} on DDS domain {}", formation::dds::to_hex(opt_.mission),
               opt_.domain);
  if (opt_.resume) {
    const auto from = resume();
    if (!from) return 2;
    first_step_ = *from;
  } else {
    publish_threat_map(0.0);
    const auto joined = Clock::now();
    const StartVerdict verdict = wait_for_start(
        node_, reports_, [this] { return std::min(commands_->matched(), threats_->matched()); },
        {n, opt_.join_timeout_s, opt_.realtime, opt_.max_clock_skew_ms, opt_.domain}, joined, interrupted_);
    if (!verdict.start()) {
      spdlog::error("{}", verdict.why);
      command(CommandKind::kStop, -1);
      return verdict.exit_code;
    }
    // (The hellos came within the second of discovery the station waits at least.)
    spdlog::info("mission start: {} agents heard; the last hello {:.2f} s after the station joined", n,
                 std::chrono::duration<double>(reports_.last_hello() - joined).count());
    if (opt_.realtime) {
      // Step 0 starts half a second from now on everyone's system clock.
      epoch_ = std::chrono::system_clock::now() + std::chrono::milliseconds(500);
      epoch_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(epoch_.time_since_epoch()).count();
      // What a successor needs to take the mission back (resume.cpp).
      write_station_record((std::filesystem::path(opt_.out) / "station.json").string(),
                           {opt_.mission, formation::dds::mission_of_text(opt_.scenario_text), epoch_ns_});
      command(CommandKind::kStart, 0, {}, epoch_ns_);
    }
  }
  const auto start = Clock::now();
  const int steps = s0.time.steps();
  int completed = first_step_;
  log::Progress progress(steps, s0.time.dt);
  for (int step = first_step_; step < steps && !interrupted_; ++step) {
    const double t = step * s0.time.dt;
    if (opt_.realtime) std::this_thread::sleep_until(epoch_ + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                                    std::chrono::duration<double>(t)));
    apply_due_commands(step, t);
    publish_threat_changes(t);
    // Real time: the start (with the assignment in force) and the threat
    // map again every second, for an agent that restarts (--rejoin),
    // reconnects, or lost a sample from its reader's history.
    const int every = std::max(1, static_cast<int>(std::lround(1.0 / s0.time.dt)));
    if (opt_.realtime && step > 0 && step % every == 0) {
      command(CommandKind::kStart, 0, {}, epoch_ns_);
      send_threat_map_again();
    }
    if (!opt_.realtime) command(CommandKind::kStep, step);
    if (resumed_) ask_for_missing_reports(step);
    if (!collect_step(step, t)) break;
    completed = step + 1;
    publish_dashboard(step, t, start, false);
    publish_foxglove(t);
    progress.update(completed, static_cast<int>(step_rows_.size()), n);
    // Lockstep: nobody left to step. Real time: the UAVs fly on without
    // the station (its own link may be the one that is down).
    if (static_cast<int>(faults_.killed().size()) == n ||
        (!opt_.realtime && static_cast<int>(faults_.lost().size() + faults_.killed().size()) == n))
      break;
  }
  // Taken back late in the mission: the reports it still lacks may come
  // after the last step, while the agents wait for the stop.
  for (const auto until = Clock::now() + std::chrono::seconds(5);
       resumed_ && !interrupted_ && Clock::now() < until && ask_for_missing_reports(steps + 1);) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    trajectory_journal_.append(csv_lines(log_late(reports_.take(steps).late)));
  }
  command(CommandKind::kStop, -1);
  if (completed > 0) publish_dashboard(completed - 1, (completed - 1) * s0.time.dt, start, true);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const bool safe = write_results(completed, wall);
  if (interrupted_) return 130;
  if (completed != steps || !faults_.lost().empty()) return 1;
  return safe ? 0 : model::kExitSafetyViolated;
}

void GroundStation::command(formation::dds::CommandKind kind, int step, std::vector<int> uavs, long long epoch_ns,
             double value) {
  if (replaying_) return;
  msg::Command c;
  c.seq(seq_++);
  c.kind(formation::dds::to_wire(kind));
  c.step(step);
  c.uavs(uavs);
  c.threat_revision(revision_);
  c.epoch_ns(epoch_ns);
  c.assignment_epoch(faults_.assignment().epoch);
  c.value(value);
  c.sent_unix_ns(unix_now_ns());
  if (kind == CommandKind::kAssign || kind == CommandKind::kStart) {
    const auto& members = faults_.assignment().members;
    c.members(std::vector<int>(members.begin(), members.end()));
  }
  commands_->write(c);
}

// A trajectory row from a UAV's report of the step at time t.
model::TrajectoryRow GroundStation::row_of(const msg::UavState& m, const model::UavSpec& uav, double t) const {
  model::TrajectoryRow r;
  r.t = t;
  r.id = uav.id;
  r.p = formation::dds::from_msg(m.position());
  r.psi = m.heading();
  r.v = m.speed();
  r.omega = m.omega();
  r.vz = m.vz();
  r.role = uav.role;
  r.alive = m.alive();
  r.rounds = m.planning().last_rounds();
  // The formation it says it flew; an epoch the station never announced
  // (a forged or corrupt sample) is recorded as the current one.
  const auto flown = flown_.count(m.epoch()) ? flown_.find(m.epoch()) : std::prev(flown_.end());
  mission::record_assignment(flown->second.uavs[timeline_.initial().uav_index(uav.id)], flown->first, r);
  return r;
}

bool GroundStation::heard_since_lost(int id, const ReportCollector::View& heard) const {
  const auto lost = lost_at_.find(id);
  const auto last = heard.heard(id);
  return lost == lost_at_.end() || (last && *last > lost->second);
}

// Not waited for: its state writer lost liveliness after its last report
// and none of its reports came for a second (liveliness alone also lapses
// for a writer on its topic that is not its agent's, for a participant
// replaced by a successor, or while this process was paused).
bool GroundStation::silent(int id, const ReportCollector::View& heard) const {
  // Judged only after a second of this process running: a station that was
  // itself paused (SIGSTOP, a starved host) finds every agent's liveliness
  // lapsed and every last report old, and must hear them first.
  if (Clock::now() - awake_since_ < std::chrono::seconds(1)) return false;
  const auto last = heard.heard(id);
  if (!states_->lapsed_after(id, last)) return false;
  return !last || Clock::now() - *last > std::chrono::seconds(1);
}

// Returns false when interrupted before the step's reports were in: the
// step is not counted as flown, and nobody is marked lost for it.
bool GroundStation::collect_step(int step, double t) {
  const model::Scenario& s = timeline_.current();
  const int n = static_cast<int>(s.uavs.size());
  Clock::time_point deadline;
  if (opt_.realtime) {
    // A report is due one period after the step started, with some slack.
    const auto due = epoch_ + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                  std::chrono::duration<double>(t + 1.5 * s.time.dt));
    deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(due - std::chrono::system_clock::now());
  } else {
    deadline = Clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
  }
  const auto all_in = [&](const ReportCollector::View& heard) {
    // This loop wakes at least every kResendAfter: a longer gap between two
    // judgements means this process was not running in between.
    const auto now = Clock::now();
    if (now - judged_at_ > kResendAfter + kResendAfter / 2) awake_since_ = now;
    judged_at_ = now;
    int have = heard.reports(step);
    for (const auto& uav : s.uavs)
      // A lost UAV is waited for again (bounded by the deadline) only once
      // it shows life: a sample of its own since it was lost.
      if ((faults_.killed().count(uav.id) || silent(uav.id, heard) ||
           (faults_.lost().count(uav.id) && !heard_since_lost(uav.id, heard))) &&
          !heard.reported(step, uav.id))
        ++have;
    return have >= n;
  };
  // Reports outstanding for a second: the step's command (lockstep) and the
  // threat map it requires go out again, every second, in case a reader
  // lost them from its history (send_threat_map_again); both are
  // idempotent for an agent that holds them.
  for (auto resend = Clock::now() + kResendAfter;
       !reports_.wait_until(std::min(deadline, resend), all_in) && !interrupted_ && Clock::now() < deadline;
       resend = Clock::now() + kResendAfter) {
    if (!opt_.realtime) command(CommandKind::kStep, step);
    send_threat_map_again();
    ++resends_;
  }
  if (interrupted_) return false;
  const ReportCollector::Collected collected = reports_.take(step);
  const auto& reports = collected.now;
  std::vector<model::TrajectoryRow> now;
  step_rows_.clear();
  for (const auto& uav : s.uavs) {
    if (faults_.killed().count(uav.id)) continue;
    const bool was_lost = faults_.lost().count(uav.id) > 0;
    const auto it = reports.find(uav.id);
    if (it == reports.end()) {
      ++outage_steps_[uav.id];
      if (!was_lost) {
        spdlog::warn("UAV {} did not report step {}, marked lost", uav.id, step);
        membership_news_.emplace_back(uav.id, false);
        ever_lost_.insert(uav.id);
        lost_at_[uav.id] = Clock::now();
      }
      continue;
    }
    if (was_lost) {
      spdlog::info("UAV {} reports again at step {}", uav.id, step);
      membership_news_.emplace_back(uav.id, true);
    }
    const msg::UavState& m = it->second;
    const model::TrajectoryRow r = row_of(m, uav, t);
    if (m.epoch() != faults_.assignment().epoch) ++old_epoch_rows_;
    logged_.insert({step, uav.id});
    rows_.push_back(r);
    now.push_back(r);
    step_rows_.push_back(r);
    planning::count_solve(solver_, m.planning().last_solve_ms(),
                          planning::solve_outcome_from_wire(m.planning().last_status()).value_or(planning::SolveOutcome::kConverged));
    last_[uav.id] = m;
    tracks_->write(m);
    for (const auto& l : m.links()) links_.push_back({t, uav.id, l.neighbour(), l.distance()});
  }
  const std::vector<model::TrajectoryRow> late = log_late(collected.late);
  // On disk before the next step: a killed station leaves every step it logged.
  std::vector<std::string> lines = csv_lines(now);
  for (auto& line : csv_lines(late)) lines.push_back(std::move(line));
  trajectory_journal_.append(lines);
  // Connectivity of this step, for anyone who listens.
  const auto series = model::connectivity_series(s, now);
  if (series.empty()) return true;
  connectivity_->write(formation::dds::to_msg(step, t, series.back()));
  return true;
}

// Reports that came after their step was collected (the station's link
// was down, the agent late, the station itself away): the UAV flew that
// step, so it is logged.
std::vector<model::TrajectoryRow> GroundStation::log_late(const std::map<int, std::map<int, msg::UavState>>& late) {
  const model::Scenario& s = timeline_.current();
  std::vector<model::TrajectoryRow> rows;
  for (const auto& [at, of_step] : late)
    for (const auto& [id, m] : of_step) {
      const int u = s.uav_index(id);
      if (u < 0 || logged_.count({at, id}) || faults_.killed().count(id)) continue;
      logged_.insert({at, id});
      rows.push_back(row_of(m, s.uavs[u], at * s.time.dt));
      rows_.push_back(rows.back());
      // Steps the station before missed: not late to this one.
      if (resumed_ && at < resumed_->at_step) ++resumed_->rows_recovered;
      else ++late_rows_[id];
    }
  return rows;
}

void GroundStation::log_event(mission::MissionEvent event) {
  if (replaying_) return;  // resume(): the events are the journal's
  event_journal_.append({mission::events_csv_line(event)});
  events_.push_back(std::move(event));
}

}  // namespace formation::ground_station
