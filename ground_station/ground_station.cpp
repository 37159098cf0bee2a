// ground_station --scenario FILE --out DIR [--lockstep | --realtime] [--commands FILE|-]
//
// Publishes the threat map, drives simulated time in lockstep (or gives the
// start epoch and observes in real time), takes operator commands (inject,
// move or remove threats; kill a UAV; cut or restore a link) on stdin or
// from a file, logs every UAV's reported state and the connectivity of the
// formation, and writes DIR/trajectory.csv, DIR/connectivity.csv,
// DIR/events.csv (operator and scenario commands with their outcome),
// DIR/links.csv (whose data each agent used at each step),
// DIR/results.json with the metrics module of formation_reference, and
// DIR/report.html (with scenario.yaml, threats.json and solver.csv, what
// formation_report needs to draw it again). Exit codes: 0 done, 2 bad input, 1 failure (agents
// never appeared or a UAV was lost without a kill command), 130 interrupted.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "formation/log/log.h"
#include "formation/log/progress.h"
#include "formation/dds/command_line.h"
#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"
#include "formation/model/communication_graph.h"
#include "formation/model/flight_record.h"
#include "formation/model/metrics.h"
#include "formation/model/output_dir.h"
#include "formation/model/scenario.h"
#include "formation/planning/assignment.h"
#include "formation/planning/fault_state.h"
#include "formation/planning/solve_outcome.h"
#include "formation/model/scenario_timeline.h"
#include "formation/report/report.h"
#include "dashboard.h"
#include "formation/model/step_figures.h"
#include "operator_commands.h"

namespace {

using namespace formation;
using ground_station::OperatorCommand;
using Clock = std::chrono::steady_clock;
std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

// The domain is another mission's (Node::other_missions): nothing was flown.
constexpr int kExitDomainInUse = 4;

struct Options {
  std::string scenario, out;
  std::string scenario_text;  // the file as read at start, kept in the output directory
  bool realtime = false;
  int domain = 0;
  std::string qos;  // --qos, else dds::default_qos_file()
  int timeout_ms = 10000;
  int join_timeout_s = 60;  // every agent heard within this at start, else exit 1
  double max_clock_skew_ms = 50;  // real time: refused above (docs/deployment.md, "Clocks")
  std::string commands = "-";  // "-": stdin; "": none
  bool reconfigure = true;
  formation::dds::Transport transport = formation::dds::Transport::kDefault;
  formation::dds::MissionId mission = 0;
  std::optional<formation::dds::Credentials> security;
  bool dashboard = true;
  ground_station::DashboardOptions dashboard_options;
};

// Reports (round −1 states) and hellos, filled from the DDS threads.
class Inbox {
 public:
  void put(const msg::UavState& m) {
    std::lock_guard lock(mutex_);
    heard_[m.id()] = Clock::now();
    heard_first_.emplace(m.id(), heard_[m.id()]);
    if (m.step() < 0) hello_.insert(m.id());
    else if (m.round() < 0) reports_[m.step()][m.id()] = m;
    // Clocks: the smallest (receipt − sending) of this UAV's samples, and
    // its own smallest of the station's commands (docs/deployment.md).
    if (m.sent_unix_ns() > 0) {
      const double up = static_cast<double>(unix_now_ns() - m.sent_unix_ns()) * 1e-9;
      const auto it = up_delay_s_.find(m.id());
      if (it == up_delay_s_.end() || up < it->second) up_delay_s_[m.id()] = up;
    }
    if (std::isfinite(m.station_delay_s()) && std::abs(m.station_delay_s()) < 1e6)
      down_delay_s_[m.id()] = m.station_delay_s();
    changed_.notify_all();
  }
  static long long unix_now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
  template <class Pred>
  bool wait(Clock::time_point deadline, Pred pred) {
    std::unique_lock lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return pred() || g_interrupted; }) && !g_interrupted;
  }
  std::set<int> hello_;
  std::map<int, Clock::time_point> heard_;  // newest sample of each UAV
  std::map<int, Clock::time_point> heard_first_;  // first sample of each UAV
  std::map<int, std::map<int, msg::UavState>> reports_;
  std::map<int, double> up_delay_s_;    // per UAV: min(station clock at receipt − its clock at sending)
  std::map<int, double> down_delay_s_;  // per UAV: its min(its clock at receipt − station clock at sending)
  std::mutex mutex_;

 private:
  std::condition_variable changed_;
};

// Operator lines, read on their own thread so a silent stdin never blocks the clock.
class CommandQueue {
 public:
  // `where`: "line 3" (stdin or --commands) or "dashboard command 2".
  void push(std::string line, std::string where) {
    std::lock_guard lock(mutex_);
    lines_.emplace_back(std::move(where), std::move(line));
  }
  std::vector<std::pair<std::string, std::string>> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(lines_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<std::string, std::string>> lines_;
};

using planning::MissionEvent;

using formation::dds::CommandKind;

class GroundStation {
 public:
  GroundStation(const model::Scenario& s, const Options& opt)
      : opt_(opt), timeline_(s), node_("ground_station", opt.qos, opt.domain, opt.mission, opt.transport, opt.security),
        faults_(timeline_.initial(), opt.reconfigure) {
    flown_[0] = timeline_.initial();
    node_.set_minimum_deadline(3.0 * s.time.dt);
    commands_ = node_.writer(formation::dds::command_topic());
    threats_ = node_.writer(formation::dds::threat_topic());
    connectivity_ = node_.writer(formation::dds::connectivity_topic());
    tracks_ = node_.writer(formation::dds::track_topic());
    for (const auto& uav : s.uavs) {
      const int id = uav.id;
      readers_[id] = node_.reader(formation::dds::state_topic(id), [this, id](const msg::UavState& m) {
            if (valid(m, id)) inbox_.put(m);
            else ++rejected_;
          });
    }
    for (const auto& f : s.faults) scheduled_.push_back(ground_station::command_of(f));
  }

  // A file is read at once; stdin on its own thread, so that a silent
  // terminal never blocks the clock. std::getline cannot be interrupted, so
  // that thread is detached and shares the queue, which outlives the station.
  void read_commands_from(std::istream& in, bool follow) {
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

  int run() {
    const model::Scenario& s0 = timeline_.initial();
    const int n = static_cast<int>(s0.uavs.size());
    if (opt_.dashboard) {
      dashboard_ = std::make_unique<ground_station::Dashboard>(
          opt_.dashboard_options, dashboard_scenario(), [this](const std::string& line) { return from_dashboard(line); });
      dashboard_->publish({{"step", -1}});
      spdlog::info("dashboard {}{}", dashboard_->url(),
                   opt_.dashboard_options.token.empty() ? "" : " (token required: ?token=...)");
    }
    publish_threat_map(0.0);
    spdlog::info("mission {} on DDS domain {}", formation::dds::to_hex(opt_.mission),
                 opt_.domain);
    // Another mission on this domain is found during discovery, before
    // anything flies: refused (its samples would be refused one by one,
    // but two missions on one domain double every reader's load). A second
    // of discovery at least, so that a running mission has been seen.
    const auto joined = Clock::now(), give_up = joined + std::chrono::seconds(opt_.join_timeout_s);
    const auto other_mission = [&] { return !node_.other_missions().empty(); };
    const auto unreachable = [&] {
      return formation::dds::unreachable_discovery_servers(node_, std::chrono::duration<double>(Clock::now() - joined).count());
    };
    // Every agent heard, and every agent's command and threat readers
    // matched on this side too (each agent checks its side before its
    // hello): the step-0 command then reaches everyone at once.
    const auto ready = [&] {
      return other_mission() || unreachable() ||
             (static_cast<int>(inbox_.hello_.size()) == n && commands_->matched() >= n && threats_->matched() >= n &&
              Clock::now() - joined >= std::chrono::seconds(1));
    };
    // (Discovery does not wake the inbox: look again every 100 ms.)
    while (!ready() && !g_interrupted && Clock::now() < give_up)
      inbox_.wait(std::min(give_up, Clock::now() + std::chrono::milliseconds(100)), ready);
    if (const auto why = unreachable()) {
      spdlog::error("{}", *why);
      command(CommandKind::kStop, -1);
      return 1;
    }
    if (!ready()) {
      const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
      spdlog::error("only {} of {} agents appeared within {} s (--join-timeout-s){}", inbox_.hello_.size(), n,
                    opt_.join_timeout_s,
                    servers && *servers ? std::string(" (discovery through ROS_DISCOVERY_SERVER=") + servers +
                                              ": is a server reachable?)"
                                        : std::string());
      command(CommandKind::kStop, -1);
      return g_interrupted ? 130 : 1;
    }
    if (other_mission()) {
      spdlog::error("DDS domain {} is in use by another mission ({}); nothing was flown: choose another --domain", opt_.domain, node_.other_missions().front());
      command(CommandKind::kStop, -1);
      return kExitDomainInUse;
    }
    if (opt_.realtime) {
      // The estimate is the smallest delay of each agent's hellos (100 ms
      // apart), so it only falls with more of them. An agent that matched
      // last under load may have sent one or two, late: seen on 24 namespace
      // hosts on one machine, a clock "73 ms behind" where all share one
      // clock. A real offset stays; a delay does not: refuse only if it
      // stays above the limit for kClockSettle.
      const auto settle = Clock::now() + kClockSettle;
      while (clock_refusal() && Clock::now() < settle && !g_interrupted)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (const auto why = clock_refusal()) {
        spdlog::error("{}", *why);
        command(CommandKind::kStop, -1);
        return 1;
      }
    }
    const auto start = Clock::now();
    // (The hellos came within the second of discovery the station waits at least.)
    spdlog::info("mission start: {} agents heard; the last hello {:.2f} s after the station joined", n,
                 std::chrono::duration<double>(last_hello() - joined).count());
    if (opt_.realtime) {
      // Step 0 starts half a second from now on everyone's system clock.
      epoch_ = std::chrono::system_clock::now() + std::chrono::milliseconds(500);
      epoch_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(epoch_.time_since_epoch()).count();
      command(CommandKind::kStart, 0, {}, epoch_ns_);
    }
    const int steps = s0.time.steps();
    int completed = 0;
    log::Progress progress(steps, s0.time.dt);
    for (int step = 0; step < steps && !g_interrupted; ++step) {
      const double t = step * s0.time.dt;
      if (opt_.realtime) std::this_thread::sleep_until(epoch_ + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                                      std::chrono::duration<double>(t)));
      apply_due_commands(step, t);
      publish_threat_changes(t);
      // Real time: the start (with the assignment in force) again every
      // second, for an agent that restarts (--rejoin) or reconnects.
      const int every = std::max(1, static_cast<int>(std::lround(1.0 / s0.time.dt)));
      if (opt_.realtime && step > 0 && step % every == 0) command(CommandKind::kStart, 0, {}, epoch_ns_);
      if (!opt_.realtime) command(CommandKind::kStep, step);
      if (!collect_step(step, t)) break;
      completed = step + 1;
      publish_dashboard(step, t, start, false);
      progress.update(completed, static_cast<int>(step_rows_.size()), n);
      // Lockstep: nobody left to step. Real time: the UAVs fly on without
      // the station (its own link may be the one that is down).
      if (static_cast<int>(faults_.killed().size()) == n ||
          (!opt_.realtime && static_cast<int>(faults_.lost().size() + faults_.killed().size()) == n))
        break;
    }
    command(CommandKind::kStop, -1);
    if (completed > 0) publish_dashboard(completed - 1, (completed - 1) * s0.time.dt, start, true);
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const bool safe = write_results(completed, wall);
    if (g_interrupted) return 130;
    if (completed != steps || !faults_.lost().empty()) return 1;
    return safe ? 0 : model::kExitSafetyViolated;
  }

 private:
  static bool valid(const msg::UavState& m, int id) { return formation::dds::check_uav_state(m, id).empty(); }

  // Real time assumes the machines' clocks agree: every agent starts step k
  // at the station's epoch + k dt by its own clock. Before the start only
  // the agents' hellos have crossed, one way: (receipt − sending) is the
  // agent's clock behind the station's plus the delay, so it is refused
  // when beyond the limit either way (an agent ahead shows a negative
  // value). nullopt when every clock is within the limit.
  static constexpr auto kClockSettle = std::chrono::seconds(3);
  std::optional<std::string> clock_refusal() {
    std::lock_guard lock(inbox_.mutex_);
    for (const auto& [id, up] : inbox_.up_delay_s_) {
      const double behind_ms = 1e3 * up;
      if (std::abs(behind_ms) > opt_.max_clock_skew_ms)
        return fmt::format(
            "UAV {}'s clock is {:.0f} ms {} the station's (from its hellos, delay included): above the limit of {:.0f} ms "
            "(--max-clock-skew-ms); synchronise the machines' clocks (NTP, chrony) before a real-time mission",
            id, std::abs(behind_ms), behind_ms > 0 ? "behind" : "ahead of", opt_.max_clock_skew_ms);
    }
    return std::nullopt;
  }

  // Per UAV, from both ways: offset = (down − up) / 2 (its clock ahead of
  // the station's), delay = (down + up) / 2 (one way, if symmetric).
  nlohmann::json clock_figures() {
    std::lock_guard lock(inbox_.mutex_);
    nlohmann::json per_uav = nlohmann::json::object();
    double worst = 0;
    for (const auto& [id, up] : inbox_.up_delay_s_) {
      const auto down = inbox_.down_delay_s_.find(id);
      if (down == inbox_.down_delay_s_.end()) continue;
      const double offset = 0.5 * (down->second - up), delay = 0.5 * (down->second + up);
      per_uav[std::to_string(id)] = {{"offset_ms", 1e3 * offset}, {"delay_ms", 1e3 * delay}};
      worst = std::max(worst, std::abs(1e3 * offset));
    }
    return {{"limit_ms", opt_.max_clock_skew_ms}, {"max_abs_offset_ms", worst}, {"per_uav", per_uav}};
  }

  void command(formation::dds::CommandKind kind, int step, std::vector<int> uavs = {}, long long epoch_ns = 0,
               double value = 0) {
    msg::Command c;
    c.seq(seq_++);
    c.kind(formation::dds::to_wire(kind));
    c.step(step);
    c.uavs(uavs);
    c.threat_revision(revision_);
    c.epoch_ns(epoch_ns);
    c.assignment_epoch(faults_.assignment().epoch);
    c.value(value);
    c.sent_unix_ns(Inbox::unix_now_ns());
    if (kind == CommandKind::kAssign || kind == CommandKind::kStart) {
      const auto& members = faults_.assignment().members;
      c.members(std::vector<int>(members.begin(), members.end()));
    }
    commands_->write(c);
  }

  // A change of membership (a kill, a UAV lost or back): the new epoch to
  // every agent, from this step on, and into the logs.
  void announce_assignment(int step, double t, const std::string& cause) {
    const auto a = faults_.take_new_assignment();
    if (!a) return;
    command(CommandKind::kAssign, step);
    model::Scenario flown = timeline_.initial();
    planning::apply_assignment(*a, flown);
    flown_[a->epoch] = flown;
    model::Scenario next = timeline_.current();
    planning::apply_assignment(*a, next);
    timeline_.change_at(t, next);
    events_.push_back({t, step, "reconfiguration", "epoch " + std::to_string(a->epoch) + " (" + cause + ")",
                       planning::describe(*a)});
    spdlog::info("t = {} s: epoch {} ({}): {}", t, a->epoch, cause,
                 planning::describe(*a));
  }

  // Every threat of the current map, as revision `revision_`.
  void publish_threat_map(double t) {
    const model::Scenario& s = timeline_.current();
    if (s.threats.empty()) return;
    ++revision_;
    for (size_t i = 0; i < s.threats.size(); ++i)
      threats_->write(formation::dds::to_msg(s.threats[i], t, static_cast<int>(i), revision_,
                                            static_cast<int>(s.threats.size())));
    for (const auto& threat : s.threats) was_active_[threat.id] = threat.active_at(t);
  }
  // A threat whose window opened or closed since the last step is
  // republished so listeners see its `active` flag change.
  void publish_threat_changes(double t) {
    const model::Scenario& s = timeline_.current();
    bool changed = false;
    for (const auto& threat : s.threats) changed = changed || was_active_[threat.id] != threat.active_at(t);
    if (changed) publish_threat_map(t);
  }

  void apply_due_commands(int step, double t) {
    // Lines typed (or piped) since the last step.
    for (auto& [where, line] : queue_->take()) {
      try {
        auto c = ground_station::parse_operator_command(line);
        if (!c) continue;
        c->text = line;
        c->where = where;
        if (c->at && *c->at + 1e-9 < t) throw ground_station::OperatorCommandError(
            "at " + std::to_string(*c->at) + ": that time has passed (now t = " + std::to_string(t) + ")");
        scheduled_.push_back(*c);
      } catch (const ground_station::OperatorCommandError& e) {
        refuse(step, t, source_of(where), line, where + ": " + e.what());
      }
    }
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
        ground_station::apply_operator_command(c, t, next, flying);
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
            refuse_unless(c.uavs.empty() ? faults_.set_loss_all(c.loss)
                                         : faults_.set_loss(c.uavs[0], c.uavs[1], c.loss));
            command(CommandKind::kLoss, step, c.uavs, 0, c.loss);
            break;
        }
        events_.push_back({t, step, source, c.text, "applied"});
        spdlog::info("t = {} s: {}", t, c.text);
      } catch (const ground_station::OperatorCommandError& e) {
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
      events_.push_back({t, step, "ground_station", (back ? "rejoin " : "lost ") + std::to_string(id),
                         back ? "reports again" : "no report"});
      announce_assignment(step, t, (back ? "UAV " : "lost UAV ") + std::to_string(id) + (back ? " back" : ""));
    }
    membership_news_.clear();
    if (!reconfigured_by.empty()) announce_assignment(step, t, reconfigured_by);
  }

  // A line typed into the dashboard: queued like a line of stdin (so that
  // a refusal is logged in events.csv the same way); the parser's refusal
  // is also returned at once for the page.
  std::string from_dashboard(const std::string& line) {
    std::string refusal;
    try {
      if (!ground_station::parse_operator_command(line)) return "nothing to do: an empty line or a comment";
    } catch (const ground_station::OperatorCommandError& e) {
      refusal = e.what();
    }
    const std::string where = "dashboard command " + std::to_string(++dashboard_commands_);
    queue_->push(line, where);
    return refusal.empty() ? "" : where + ": " + refusal;
  }

  // What the dashboard's page needs once: names, limits, the map's extent.
  nlohmann::json dashboard_scenario() const {
    const model::Scenario& s = timeline_.initial();
    nlohmann::json uavs = nlohmann::json::array(), bounds = nlohmann::json::array();
    for (const auto& u : s.uavs) {
      uavs.push_back({{"id", u.id}, {"role", report::role_index(u.role)}});
      bounds.push_back({u.position.x(), u.position.y()});
    }
    for (double t = 0; t <= s.time.duration; t += std::max(1.0, s.time.duration / 20)) {
      const Eigen::Vector3d p = s.leader.position_at(t);
      bounds.push_back({p.x(), p.y()});
    }
    for (const auto& th : s.threats) {
      const Eigen::Vector2d c = th.kind == model::ThreatKind::kMountain ? th.center : th.position.head<2>();
      const double r = th.kind == model::ThreatKind::kMountain ? th.radius : th.range;
      bounds.push_back({c.x() - r, c.y() - r});
      bounds.push_back({c.x() + r, c.y() + r});
    }
    return {{"name", s.name},
            {"mission", formation::dds::to_hex(opt_.mission)},
            {"domain", opt_.domain},
            {"mode", opt_.realtime ? "realtime" : "lockstep"},
            {"steps", s.time.steps()},
            {"dt", s.time.dt},
            {"limits", {{"d_min", s.safety.d_min}, {"comm_range", s.safety.comm_range},
                        {"link_limit", s.safety.link_limit()}}},
            {"uavs", uavs},
            {"bounds", bounds}};
  }

  // The step just collected, for the page: positions, links and their
  // state, the threats in force, jammed sectors, the latest events.
  void publish_dashboard(int step, double t, Clock::time_point start, bool finished) {
    if (!dashboard_) return;
    const model::Scenario& s = timeline_.current();
    nlohmann::json uavs = nlohmann::json::array(), links = nlohmann::json::array(), threats = nlohmann::json::array(),
                   sectors = nlohmann::json::array(), events = nlohmann::json::array();
    int alive = 0;
    for (const auto& r : step_rows_) {
      uavs.push_back({{"id", r.id}, {"role", report::role_index(r.role)}, {"alive", r.alive},
                      {"x", r.p.x()}, {"y", r.p.y()}, {"z", r.p.z()}});
      alive += r.alive;
    }
    const double link_limit = s.safety.link_limit();
    for (size_t a = 0; a < step_rows_.size(); ++a)
      for (size_t b = a + 1; b < step_rows_.size(); ++b) {
        const auto &ra = step_rows_[a], &rb = step_rows_[b];
        if (!ra.alive || !rb.alive) continue;
        const double d = (ra.p - rb.p).norm();
        if (d > s.safety.comm_range) continue;
        const char* state = faults_.radio().is_cut(ra.id, rb.id) ? "cut" : d > link_limit ? "stretched" : "ok";
        links.push_back({{"a", ra.id}, {"b", rb.id}, {"state", state}});
      }
    for (const auto& th : s.threats)
      if (th.active_at(t)) threats.push_back(report::map_threat(th));
    if (!step_rows_.empty())
      for (const auto& f : model::step_figures(timeline_, step_rows_))
        for (const auto& q : f.sectors)
          sectors.push_back({q.jammer, q.threat, q.site.x(), q.site.y(), q.bearing, q.half_angle, q.inner, q.outer});
    for (size_t k = events_.size() > 30 ? events_.size() - 30 : 0; k < events_.size(); ++k)
      events.push_back({{"t", events_[k].t}, {"source", events_[k].source}, {"command", events_[k].command},
                        {"outcome", events_[k].outcome}});
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    dashboard_->publish({{"step", step},
                         // Real time: step k began at start_unix_s + k dt.
                         {"start_unix_s", opt_.realtime ? static_cast<double>(epoch_ns_) * 1e-9 : 0.0},
                         {"steps", timeline_.initial().time.steps()},
                         {"t", t},
                         {"real_time_factor", wall > 0 ? (step + 1) * s.time.dt / wall : 0.0},
                         {"alive", alive},
                         {"uavs_total", timeline_.initial().uavs.size()},
                         {"uavs", uavs},
                         {"links", links},
                         {"threats", threats},
                         {"sectors", sectors},
                         {"events", events},
                         {"finished", finished}});
  }

  // When the newest of the agents' first samples came.
  Clock::time_point last_hello() {
    std::lock_guard lock(inbox_.mutex_);
    Clock::time_point last{};
    for (int id : inbox_.hello_) last = std::max(last, inbox_.heard_first_[id]);
    return last;
  }

  // events.csv's source of a command from `where`.
  static std::string source_of(const std::string& where) {
    if (where.rfind("scenario faults", 0) == 0) return "scenario";
    return where.rfind("dashboard", 0) == 0 ? "dashboard" : "operator";
  }

  static void refuse_unless(const std::string& refusal) {
    if (!refusal.empty()) throw ground_station::OperatorCommandError(refusal);
  }

  void refuse(int step, double t, const std::string& source, const std::string& line, const std::string& why) {
    spdlog::warn("command refused: {}", why);
    events_.push_back({t, step, source, line, "refused: " + why});
  }

  // A trajectory row from a UAV's report of the step at time t.
  model::TrajectoryRow row_of(const msg::UavState& m, const model::UavSpec& uav, double t) const {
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
    // The formation it says it flew; an epoch the station never announced
    // (a forged or corrupt sample) is recorded as the current one.
    const auto flown = flown_.count(m.epoch()) ? flown_.find(m.epoch()) : std::prev(flown_.end());
    planning::record_assignment(flown->second.uavs[timeline_.initial().uav_index(uav.id)], flown->first, r);
    return r;
  }

  bool heard_since_lost(int id) const {
    const auto lost = lost_at_.find(id);
    const auto heard = inbox_.heard_.find(id);
    return lost == lost_at_.end() || (heard != inbox_.heard_.end() && heard->second > lost->second);
  }

  // Not waited for: its state writer lost liveliness and none of its
  // reports came for a second (liveliness alone also lapses for a writer on
  // its topic that is not its agent's, or while this process was paused).
  bool silent(int id) {
    const auto* r = readers_.at(id);
    if (!(r->ever_alive() && r->alive_writers() == 0)) return false;
    const auto it = inbox_.heard_.find(id);
    return it == inbox_.heard_.end() || Clock::now() - it->second > std::chrono::seconds(1);
  }

  // Returns false when interrupted before the step's reports were in: the
  // step is not counted as flown, and nobody is marked lost for it.
  bool collect_step(int step, double t) {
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
    inbox_.wait(deadline, [&] {
      const auto it = inbox_.reports_.find(step);
      int have = it == inbox_.reports_.end() ? 0 : static_cast<int>(it->second.size());
      for (const auto& uav : s.uavs)
        // A lost UAV is waited for again (bounded by the deadline) only once
        // it shows life: a sample of its own since it was lost.
        if ((faults_.killed().count(uav.id) || silent(uav.id) || (faults_.lost().count(uav.id) && !heard_since_lost(uav.id))) &&
            !(it != inbox_.reports_.end() && it->second.count(uav.id)))
          ++have;
      return have >= n;
    });
    if (g_interrupted) return false;
    std::lock_guard lock(inbox_.mutex_);
    const auto& reports = inbox_.reports_[step];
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
      planning::count_solve(solver_, m.solve_ms(),
                            planning::solve_outcome_from_wire(m.solver_status()).value_or(planning::SolveOutcome::kConverged));
      last_[uav.id] = m;
      tracks_->write(m);
      for (const auto& l : m.links()) links_.push_back({t, uav.id, l.neighbour(), l.distance()});
    }
    // Reports that came after their step was collected (the station's link
    // was down, the agent late): the UAV flew that step, so it is logged.
    for (auto it = inbox_.reports_.begin(); it != inbox_.reports_.lower_bound(step); ++it)
      for (const auto& [id, m] : it->second) {
        if (logged_.count({it->first, id}) || faults_.killed().count(id)) continue;
        logged_.insert({it->first, id});
        rows_.push_back(row_of(m, s.uavs[s.uav_index(id)], it->first * s.time.dt));
        ++late_rows_[id];
      }
    inbox_.reports_.erase(inbox_.reports_.begin(), inbox_.reports_.lower_bound(step));
    // Connectivity of this step, for anyone who listens.
    const auto series = model::connectivity_series(s, now);
    if (series.empty()) return true;
    msg::ConnectivityReport c;
    c.step(step);
    c.sim_time(t);
    for (const auto& [a, b] : series.back().links) {
      msg::Edge e;
      e.a(a);
      e.b(b);
      c.edges().push_back(e);
    }
    c.components(series.back().components);
    c.lambda2(series.back().lambda2);
    c.link_breaks(series.back().link_breaks);
    connectivity_->write(c);
    return true;
  }

  // Writes the logs and results.json; false when the flight broke a safety figure.
  bool write_results(int completed, double wall) {
    // Late rows were appended after later steps: back into time order
    // (stable: a step's rows keep the file's order, late ones after).
    std::stable_sort(rows_.begin(), rows_.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
    // The last reports carry each agent's cumulative counters.
    unsigned long long sent = 0, received = 0, rounds = 0, states = 0, bytes_in = 0, dropped = rejected_, misses = 0, holds = 0, shortfalls = 0, bytes = 0,
                       foreign = 0;
    double max_shortfall = 0;
    double age = 0, solve = 0, wait = 0, publish = 0;
    for (const auto& [id, m] : last_) {
      sent += m.sent();
      received += m.received();
      rounds += m.round_received();
      states += m.state_received();
      dropped += m.dropped();
      misses += m.misses();
      holds += m.holds();
      shortfalls += m.split_shortfalls();
      max_shortfall = std::max(max_shortfall, m.max_split_shortfall_m());
      bytes += m.bytes_sent();
      bytes_in += m.bytes_received();
      foreign += m.foreign();
      age += m.mean_age_s();
      solve += m.solve_s();
      wait += m.wait_s();
      publish += m.publish_s();
    }
    const double agents = last_.empty() ? 1.0 : static_cast<double>(last_.size());
    int deadline_misses = 0;
    for (const auto& [id, reader] : readers_) deadline_misses += reader->deadline_misses();
    const double steps = std::max(1, completed);
    const model::Scenario& s0 = timeline_.initial();
    const model::MissionResults results = model::compute_results(timeline_, rows_, solver_, wall, "distributed");
    nlohmann::json json = results.to_json();
    json["comms"] = {{"messages_sent", sent},
                     {"messages_received", received},
                     // Neighbour-only delivery (docs/distributed.md): a round
                     // sample (plan and prices) reaches only the UAV it is addressed to.
                     {"round_samples_received", rounds},
                     {"round_samples_received_per_step", rounds / steps},
                     // States reach only the UAVs that could be within
                     // radio range (planning/state_scope.h); hellos not counted.
                     {"state_samples_received", states},
                     {"state_samples_received_per_step", states / steps},
                     {"messages_dropped", dropped},
                     {"neighbour_misses", misses},
                     {"holds", holds},
                     {"split_shortfalls", shortfalls},
                     {"max_split_shortfall_m", max_shortfall},
                     {"state_deadline_misses", deadline_misses},
                     {"mean_age_s", last_.empty() ? 0.0 : age / agents},
                     {"payload_bytes_sent", bytes},
                // Samples of another mission (another --mission on this domain), refused.
                {"foreign_samples_refused", foreign + node_.foreign_samples()},
                     {"payload_bytes_per_step", bytes / steps},
                     // What the agents took, every delivery counted: a broadcast
                     // sample counts once per reader here, once in the above.
                     {"payload_bytes_received_per_step", bytes_in / steps}};
    // Mean per agent and step [ms]: local solving, waiting for neighbours
    // and the clock, writing samples.
    json["step_time_ms"] = {{"solving", 1e3 * solve / agents / steps},
                            {"waiting", 1e3 * wait / agents / steps},
                            {"messaging", 1e3 * publish / agents / steps}};
    json["real_time_factor"] = wall > 0 ? completed * s0.time.dt / wall : 0.0;
    json["mode"] = opt_.realtime ? "realtime" : "lockstep";
    json["clocks"] = clock_figures();
    if (opt_.realtime && json["clocks"]["max_abs_offset_ms"].get<double>() > opt_.max_clock_skew_ms)
      spdlog::warn("a clock drifted beyond the limit during the mission: {}", json["clocks"].dump());
    // Real time: step k began at start_unix_s + k dt (system clock), so
    // wall-clock fault times (deploy/run-netns.sh) map onto steps.
    if (opt_.realtime) json["start_unix_s"] = static_cast<double>(epoch_ns_) * 1e-9;
    // SIGINT/SIGTERM: the steps flown so far are kept and said to be all.
    json["interrupted"] = g_interrupted.load();
    json["lost_uavs"] = std::vector<int>(faults_.lost().begin(), faults_.lost().end());
    json["killed_uavs"] = std::vector<int>(faults_.killed().begin(), faults_.killed().end());
    nlohmann::json outages = nlohmann::json::object(), late = nlohmann::json::object();
    for (const auto& [id, n] : outage_steps_) outages[std::to_string(id)] = n;
    for (const auto& [id, n] : late_rows_) late[std::to_string(id)] = n;
    json["faults"] = {{"reconfigure", faults_.reconfigures()},
                      {"assignment_epoch", faults_.assignment().epoch},
                      {"ever_lost_uavs", std::vector<int>(ever_lost_.begin(), ever_lost_.end())},
                      {"outage_steps", outages},
                      {"late_rows", late},
                      {"rows_on_an_older_epoch", old_epoch_rows_},
                      {"uncovered_threats", faults_.assignment().uncovered}};
    json["threat_map_changes"] = timeline_.changes();
    json["events"] = static_cast<int>(events_.size());
    const std::filesystem::path out(opt_.out);
    model::write_trajectory_csv((out / "trajectory.csv").string(), rows_);
    model::write_connectivity_csv((out / "connectivity.csv").string(), model::connectivity_series(s0, rows_));
    planning::write_events_csv((out / "events.csv").string(), events_);
    std::ostringstream links;
    links << "t,id,neighbour,distance\n";
    for (const auto& l : links_) links << l.t << "," << l.id << "," << l.neighbour << "," << l.distance << "\n";
    model::write_text_atomically((out / "links.csv").string(), links.str());
    model::write_text_atomically((out / "results.json").string(), json.dump(2) + "\n");
    // What formation_report needs besides the above, then the report itself.
    model::write_scenario_copy(opt_.out, opt_.scenario_text);
    model::write_threat_timeline((out / "threats.json").string(), timeline_);
    model::write_solver_csv((out / "solver.csv").string(), solver_.solve_ms);
    const auto report_start = Clock::now();
    const std::string report = report::write_report(opt_.out);
    spdlog::info("report {} written in {:.2f} s", report,
                 std::chrono::duration<double>(Clock::now() - report_start).count());
    std::printf("%s (distributed, %s): %d steps in %.2f s wall (%.0fx real time); P_r %.3f, P_m %.3f, energy %.4g J, "
                "min separation %.1f m, connected %.3f\nresults: %s\n",
                s0.name.c_str(), opt_.realtime ? "realtime" : "lockstep", completed, wall,
                json["real_time_factor"].get<double>(), results.p_r.overall, results.p_m.overall, results.energy_j,
                results.min_separation_m, results.connected_fraction, (out / "results.json").string().c_str());
    std::printf("%s\n", results.safety.summary().c_str());
    if (!results.safety.ok) spdlog::info("{}", results.safety.summary());
    return results.safety.ok;
  }

  Options opt_;
  model::ScenarioTimeline timeline_;
  // The inbox outlives the node: DDS threads write into it until the node is gone.
  Inbox inbox_;
  std::atomic<unsigned long long> rejected_{0};
  std::shared_ptr<CommandQueue> queue_ = std::make_shared<CommandQueue>();
  formation::dds::Node node_;
  std::unique_ptr<formation::dds::Writer<msg::Command>> commands_;
  std::unique_ptr<formation::dds::Writer<msg::Threat>> threats_;
  std::unique_ptr<formation::dds::Writer<msg::ConnectivityReport>> connectivity_;
  std::unique_ptr<formation::dds::Writer<msg::UavState>> tracks_;
  long long epoch_ns_ = 0;
  std::map<int, formation::dds::Reader<msg::UavState>*> readers_;
  std::vector<OperatorCommand> scheduled_;
  std::vector<MissionEvent> events_;
  std::map<std::string, bool> was_active_;
  std::vector<model::TrajectoryRow> rows_;
  std::map<int, msg::UavState> last_;
  struct LinkUse {
    double t;
    int id, neighbour;
    double distance;
  };
  std::vector<LinkUse> links_;  // whose data each agent used, per step
  model::SolverStats solver_;
  planning::FaultState faults_;
  std::map<int, model::Scenario> flown_;  // the file's scenario under each epoch's assignment
  std::vector<std::pair<int, bool>> membership_news_;  // (id, back) seen while collecting a step
  std::set<int> ever_lost_;
  std::map<int, Clock::time_point> lost_at_;
  std::set<std::pair<int, int>> logged_;  // (step, id) of every row
  std::map<int, int> late_rows_;          // rows logged from reports that came after their step
  std::map<int, int> outage_steps_;  // steps each UAV (not killed) did not report
  long long old_epoch_rows_ = 0;
  std::chrono::system_clock::time_point epoch_;
  int seq_ = 0, revision_ = -1;
  std::vector<model::TrajectoryRow> step_rows_;  // the last step collected
  std::atomic<int> dashboard_commands_{0};
  // Last: its server threads call into the members above, so it goes first.
  std::unique_ptr<ground_station::Dashboard> dashboard_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground station: threats, operator commands, lockstep clock, connectivity and trajectory logs"};
  Options opt;
  bool lockstep = false;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--out", opt.out, "output directory")->required();
  auto* ls = app.add_flag("--lockstep", lockstep, "drive simulated time (default)");
  app.add_flag("--realtime", opt.realtime, "agents run on the wall clock; only observe")->excludes(ls);
  app.add_option("--domain", opt.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)")
      ->envname("ROS_DOMAIN_ID")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(0, 232));
  app.add_option("--qos", opt.qos,
                 "QoS profiles XML (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else the installed "
                 "share/uav_formation/dds/formation_qos.xml)")
      ->check(CLI::ExistingFile);
  std::string transport = "default";
  app.add_option("--transport", transport,
                 "default (shared memory on one host, UDP across) or udp (UDPv4 only, no data sharing: "
                 "as between machines)")
      ->check(CLI::IsMember({"default", "udp"}));
  app.add_option("--max-clock-skew-ms", opt.max_clock_skew_ms,
                 "real time: refuse to start when an agent's clock is off the station's by more (default 50)")
      ->check(CLI::Range(0.1, 60000.0));
  app.add_option("--timeout-ms", opt.timeout_ms, "lockstep: wait per step for the agents' reports")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, 600000));
  app.add_option("--join-timeout-s", opt.join_timeout_s,
                 "wait this long for every agent to appear at start, else stop them and exit 1 (default 60)")
      ->envname("FORMATION_JOIN_TIMEOUT_S")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, 3600));
  app.add_flag("!--no-reconfigure", opt.reconfigure,
               "ablation: a lost UAV's slot and targets are not reassigned (docs/faults.md)");
  bool check_only = false;
  app.add_flag("--check", check_only, "only check the scenario and the options, start nothing");
  app.add_option("--commands", opt.commands,
                 "operator commands, one per line: '-' stdin (default), a file, or '' for none");
  app.add_flag("!--no-dashboard", opt.dashboard, "serve no dashboard");
  app.add_option("--dashboard-host", opt.dashboard_options.host,
                 "address the dashboard listens on (default 127.0.0.1; any other needs a token)");
  app.add_option("--dashboard-port", opt.dashboard_options.port, "its port (default 0: any free one, printed at start)")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(0, 65535));
  app.add_option("--dashboard-token", opt.dashboard_options.token,
                 "a token every dashboard request must carry (default: $FORMATION_DASHBOARD_TOKEN)")
      ->envname("FORMATION_DASHBOARD_TOKEN");
  std::string mission;
  app.add_option("--mission", mission,
                 "the mission's identity, 1-16 hex digits (default: derived from the scenario file's bytes); "
                 "samples of another mission are refused, and a domain another mission uses is refused");
  std::string keystore;
  formation::dds::add_security_option(app, keystore);
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("ground_station", log_level);
  if (!formation::dds::load_security_option(keystore, "ground_station", opt.security)) return 2;
  if (opt.qos.empty()) {
    try {
      opt.qos = formation::dds::default_qos_file();
    } catch (const std::runtime_error& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  if (const auto id = formation::dds::mission_option(mission, opt.scenario)) {
    opt.mission = *id;
  } else {
    spdlog::error("--mission {}: expected 1 to 16 hex digits", mission);
    return 2;
  }
  if (transport == "udp") opt.transport = formation::dds::Transport::kUdp;
  if (opt.dashboard)
    if (const auto refusal = ground_station::check_dashboard_options(opt.dashboard_options)) {
      spdlog::error("{}", *refusal);
      return 2;
    }
  model::Scenario scenario;
  try {
    scenario = model::load_scenario(opt.scenario);
    opt.scenario_text = model::read_text_file(opt.scenario);
  } catch (const model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::ifstream command_file;
  if (!opt.commands.empty() && opt.commands != "-") {
    command_file.open(opt.commands);
    if (!command_file) {
      spdlog::error("--commands {}: cannot open file", opt.commands);
      return 2;
    }
  }
  if (check_only) {
    // One summary line, then the UAV ids as the parser read them: the
    // launcher takes them from here rather than from the YAML text.
    std::printf("%s: %zu UAVs, %g s, %zu threats, %zu faults\n", scenario.name.c_str(), scenario.uavs.size(),
                scenario.time.duration, scenario.threats.size(), scenario.faults.size());
    std::printf("uav_ids:");
    for (const auto& uav : scenario.uavs) std::printf(" %d", uav.id);
    std::printf("\n");
    return 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    std::filesystem::create_directories(opt.out);
    GroundStation station(scenario, opt);
    if (opt.commands == "-") station.read_commands_from(std::cin, true);
    else if (!opt.commands.empty()) station.read_commands_from(command_file, false);
    const int rc = station.run();
    formation::dds::exit_code_if_leaving_hangs(rc);
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
