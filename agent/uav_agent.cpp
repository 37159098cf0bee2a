// uav_agent --scenario FILE --id K [--lockstep | --realtime]
//
// One UAV of the formation as its own process. The distributed method is
// the transport-free LocalPlanner (common/planning/): this node only moves
// its messages over Fast DDS, keeps the clock (lockstep or real time) and
// applies the ground station's threat map and commands (step, stop, kill,
// cut, restore). docs/distributed.md describes the protocol.
// Exit codes: 0 done (or killed by command), 2 bad input, 1 failure.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "formation/log/log.h"
#include "formation/dds/command_line.h"
#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "formation/planning/local_planner.h"
#include "formation/planning/radio.h"
#include "formation/planning/step_runner.h"
#include "dds_exchange.h"
#include "mailbox.h"

namespace {

using namespace formation;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
  std::string scenario;
  int id = 0;
  bool realtime = false;
  int domain = 0;
  std::string qos;  // --qos, else dds::default_qos_file()
  int rounds = 3;
  int timeout_ms = 2000;
  int join_timeout_s = 60;  // discovery: every peer matched within this, or exit 1
  bool rejoin = false;
  formation::dds::Transport transport = formation::dds::Transport::kDefault;
  formation::dds::MissionId mission = 0;
  std::optional<formation::dds::Credentials> security;
  double clock_offset_ms = 0;  // fault injection: this agent's clock is off by this much
};

class UavAgent {
 public:
  UavAgent(const model::Scenario& scenario, const Options& options)
      : s_(scenario), opt_(options), radio_(scenario.safety.comm_range, scenario.links.loss, scenario.links.seed),
        node_("uav" + std::to_string(options.id), options.qos, options.domain, options.mission, options.transport,
              options.security),
        planner_(scenario, options.id, planner_settings(scenario)) {
    const int id = options.id;
    for (const auto& uav : s_.uavs) members_.insert(uav.id);
    for (const auto& pair : s_.links.pairs) radio_.set_loss(pair.a, pair.b, pair.loss);
    node_.set_minimum_deadline(3.0 * s_.time.dt);
    exchange_ = std::make_unique<agent::DdsExchange>(
        node_, mail_, s_, id, [this](int step, int round) { return round_deadline(step, round); }, silence());
    exchange_->decorate_states([this](msg::UavState& m) { fill_report(m); });
    runner_ = std::make_unique<planning::StepRunner>(planner_, *exchange_, radio_);
    threat_reader_ = node_.reader(formation::dds::threat_topic(), [this](const msg::Threat& m) {
      const auto parsed = formation::dds::from_msg(m);
      if (!parsed.threat) {
        // Said a few times, then only counted: a flood must not flood the log.
        if (++rejected_threats_ <= 3)
          spdlog::warn("threat sample refused: {}{}", parsed.error,
                       rejected_threats_ == 3 ? " (further refusals only counted)" : "");
        ++rejected_;
        return;
      }
      mail_.put_threat(m);
    });
    command_reader_ = node_.reader(formation::dds::command_topic(), [this](const msg::Command& c) {
      note_station_clock(c);
      mail_.put_command(c);
    });
    if (options.rejoin)
      node_.reader(formation::dds::track_topic(), [this, id](const msg::UavState& m) {
        if (m.id() == id && formation::dds::check_uav_state(m, id).empty()) mail_.put_track(m);
      });
  }

  // run()'s code for "join again with a new participant" (see wait_for_peers).
  static constexpr int kJoinAgain = -1;

  int run() {
    if (!opt_.rejoin) {
      const Joined joined = wait_for_peers();
      if (joined == Joined::kStalled) return kJoinAgain;
      if (joined == Joined::kFailed) return g_interrupted ? 130 : 1;
    } else if (!rejoin()) {
      return g_interrupted ? 130 : 1;
    }
    const int steps = s_.time.steps();
    for (int step = first_step_; step < steps; ++step) {
      if (g_interrupted) return 130;
      const auto wait_start = Clock::now();
      if (opt_.realtime) {
        std::this_thread::sleep_until(step_start(step));
        if (mail_.stopped()) return 0;
        note_ground_station();
      } else {
        // The ground station drives time; it may have stopped (end or
        // Ctrl-C), or be gone for good (silent and its writer not alive).
        // Lost is judged over this loop's own polls: a poll that comes
        // late (this process was paused) starts the judgement afresh.
        const auto silent_since = Clock::now();
        auto last_poll = silent_since;
        Clock::duration lost_for{};
        while (!mail_.wait_for_step(step, Clock::now() + std::chrono::milliseconds(200))) {
          if (mail_.stopped() || g_interrupted) return mail_.stopped() ? 0 : 130;
          const auto now = Clock::now();
          const auto gap = now - last_poll;
          last_poll = now;
          lost_for = gap > std::chrono::seconds(1) || !ground_station_lost() ? Clock::duration{} : lost_for + gap;
          const bool gone = lost_for > kGroundStationGrace;
          if (gone || now - silent_since > std::chrono::seconds(60)) {
            spdlog::warn("ground station {} before step {}; stopping",
                         gone ? "lost" : "silent for 60 s", step);
            return 1;
          }
        }
      }
      wait_s_ += seconds_since(wait_start);
      // Fallen behind (paused, descheduled, restarted): the vehicle kept
      // flying its last plan meanwhile; catch up to the mission's step.
      step = catch_up(step);
      if (step >= steps) break;
      apply_commands(step);
      if (killed_) {
        spdlog::warn("lost by ground-station command at step {}, leaving the formation",
                     step);
        return 0;
      }
      apply_assignment();
      apply_threats();
      if (!fly_step(step)) return 1;
    }
    return 0;
  }

 private:
  static planning::PlannerSettings planner_settings(const model::Scenario& s) {
    planning::PlannerSettings settings;
    settings.solver = planning::solver_settings_for(s);
    return settings;
  }

  // This machine's system clock (shifted by --clock-offset-ms, the fault
  // injection of a clock that is not synchronised).
  std::chrono::system_clock::time_point system_now() const {
    return std::chrono::system_clock::now() + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                   std::chrono::duration<double, std::milli>(opt_.clock_offset_ms));
  }
  long long system_now_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(system_now().time_since_epoch()).count();
  }
  // The smallest (receipt − sending) over the station's commands: this
  // clock's offset to the station's plus the one-way delay. The station
  // pairs it with the same from the other way (its receipt of this agent's
  // states) for the offset (docs/deployment.md, "Clocks").
  void note_station_clock(const msg::Command& c) {
    if (c.sent_unix_ns() <= 0) return;
    const double d = static_cast<double>(system_now_ns() - c.sent_unix_ns()) * 1e-9;
    double seen = station_delay_s_.load();
    while ((std::isnan(seen) || d < seen) && !station_delay_s_.compare_exchange_weak(seen, d)) {
    }
  }

  // Real time: step k starts at the ground station's epoch + k dt of the
  // system clock (shared across machines when their clocks are synchronised).
  Clock::time_point step_start(int step) const {
    const auto sys_now = system_now();
    const auto start = std::chrono::system_clock::time_point(std::chrono::nanoseconds(epoch_ns_)) +
                       std::chrono::duration_cast<std::chrono::system_clock::duration>(
                           std::chrono::duration<double>(step * s_.time.dt));
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(start - sys_now);
  }

  // Announces itself (hello, step −1) once every writer has matched its
  // readers, until the ground station starts step 0 (lockstep) or sends
  // the start epoch (real time).
  enum class Joined { kStarted, kFailed, kStalled };
  // With DDS Security, Fast DDS 2.9.1 sometimes never completes the
  // authentication handshake of a pair of participants that start together
  // (docs/security.md): neither gives up nor retries, and their endpoints
  // never match. A participant that has not matched every peer after
  // kJoinPatience is replaced by a new one (a new handshake with everyone),
  // before anything is flown; kStalled says so to main().
  static constexpr auto kJoinPatience = std::chrono::seconds(8);
  Joined wait_for_peers() {
    const int n = static_cast<int>(s_.uavs.size());
    const auto deadline = Clock::now() + std::chrono::seconds(opt_.join_timeout_s);
    const auto patience = Clock::now() + kJoinPatience;
    // Every writer matched: the state's by everyone (the ground station too),
    // each round writer by its one receiver; and, on this side, every
    // reader matched by its sender's writer (discovery runs on the two sides
    // apart, and a sample reaching a reader that does not know its writer
    // yet is dropped). The ground station starts the mission only when
    // every agent says so.
    const auto peers_matched = [&] {
      int matched = exchange_->peers_matched() + 1;
      // The ground station counts as matched once its commands and threats
      // reach this agent: the step-0 command it sends on the last hello
      // would otherwise wait for this side's discovery, and the others'
      // step 0 would time out on this agent. Seen before this check in 4 of
      // 45 24-UAV lockstep runs: the runs parted from the swarm's at step 0,
      // and in the one that named it, the late agent was the last to join,
      // its hello sent the moment its own endpoints matched.
      if (command_reader_->matched() < 1 || threat_reader_->matched() < 1) --matched;
      return std::min(matched, exchange_->state_readers());
    };
    bool all_participants = false;
    const auto say_participants = [&] {
      // The other n - 1 agents and the ground station.
      if (all_participants || node_.mission_participants() < n) return;
      all_participants = true;
      spdlog::info("all {} participants discovered {:.2f} s after joining", n, seconds_since(joined_));
    };
    while (peers_matched() < n) {
      say_participants();
      if (Clock::now() > deadline || g_interrupted || mail_.stopped()) {
        spdlog::warn("peers not discovered within {} s (--join-timeout-s)", opt_.join_timeout_s);
        return Joined::kFailed;
      }
      if (const auto why = formation::dds::unreachable_discovery_servers(
              node_, opt_.join_timeout_s - std::chrono::duration<double>(deadline - Clock::now()).count())) {
        spdlog::error("{}", *why);
        return Joined::kFailed;
      }
      if (opt_.security && Clock::now() > patience) {
        spdlog::warn("DDS Security: {} of {} peers matched after {} s; joining again with a new participant",
                     peers_matched(), n,
                     std::chrono::duration_cast<std::chrono::seconds>(kJoinPatience).count());
        return Joined::kStalled;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The discovery figures of docs/deployment.md: from making the
    // participant to every other participant discovered, and to every
    // peer's endpoints matched.
    say_participants();
    spdlog::info("all {} peers matched {:.2f} s after joining", n, seconds_since(joined_));
    while (true) {
      if (Clock::now() > deadline || g_interrupted || mail_.stopped()) return Joined::kFailed;
      // Before the start it has sent no command yet: only its writer's
      // liveliness says it went away.
      if (command_reader_->ever_alive() && command_reader_->alive_writers() == 0) {
        spdlog::warn("ground station lost before the start; stopping");
        return Joined::kFailed;
      }
      exchange_->send_state(runner_->hello(), model::Control{}, std::nullopt);
      const auto poll = Clock::now() + std::chrono::milliseconds(100);
      if (opt_.realtime) {
        if (const auto epoch = mail_.wait_for_epoch(poll)) {
          epoch_ns_ = *epoch;
          return Joined::kStarted;
        }
      } else if (mail_.wait_for_step(0, poll)) {
        return Joined::kStarted;
      }
    }
  }

  // The step the mission is at: in lockstep the newest the ground station
  // opened, in real time the wall clock's. Steps in between are flown
  // blind: the first control of the plan, as the autopilot would have kept
  // doing; nothing is published for them (the ground station logged them
  // without this UAV).
  int catch_up(int step) {
    int now = step;
    if (opt_.realtime) {
      const auto since = std::chrono::duration<double>(Clock::now() - step_start(0)).count();
      now = std::max(step, static_cast<int>(std::floor(since / s_.time.dt)));
    } else {
      now = std::max(step, mail_.latest_step());
    }
    if (now == step) return step;
    now = std::min(now, s_.time.steps());
    spdlog::warn("{} steps behind at step {}, flying them on the last plan", now - step,
                 step);
    for (int k = step; k < now; ++k) runner_->coast(k);
    return now;
  }

  // The newest assignment the ground station announced: every agent
  // computes the same formation from its members (planning/assignment.h).
  void apply_assignment() {
    const auto a = mail_.assignment();
    if (a.epoch <= planner_.epoch()) return;
    members_ = std::set<int>(a.members.begin(), a.members.end());
    planner_.set_assignment(planning::assign(s_, members_, a.epoch));
  }

  // Real time: a lost ground station does not stop the formation; it flies
  // on with the last threat map and takes up the station's commands again
  // when it is back (said once each way).
  void note_ground_station() {
    const bool lost = ground_station_lost();
    if (lost != ground_station_away_)
      spdlog::info("ground station {}; {}", lost ? "lost" : "back",
                   lost ? "flying on with the last threat map" : "following its commands again");
    ground_station_away_ = lost;
  }

  // A restarted agent: the mission's clock (the start epoch or the step
  // opened), the threat map and the assignment from the transient-local
  // topics, and its own last state from the ground station's track.
  bool rejoin() {
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    if (opt_.realtime) {
      const auto epoch = mail_.wait_for_epoch(deadline);
      if (!epoch) {
        spdlog::warn("--rejoin: no mission start heard within 30 s");
        return false;
      }
      epoch_ns_ = *epoch;
    } else {
      while (mail_.latest_step() < 0) {
        if (Clock::now() > deadline || g_interrupted || mail_.stopped()) {
          spdlog::warn("--rejoin: the ground station opened no step within 30 s");
          return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    const auto track = mail_.wait_for_track(deadline);
    if (!track) {
      spdlog::warn("--rejoin: no track of this UAV from the ground station within 30 s");
      return false;
    }
    // The track is the report of its last logged step: the state at that
    // step's start and the control flown over it.
    model::VehicleState last;
    last.pose << formation::dds::from_msg(track->position()), track->heading();
    last.speed = track->speed();
    planner_.resume(model::step(last, {track->speed(), track->omega(), track->vz()}, s_.time.dt), track->step() + 1);
    first_step_ = track->step() + 1;
    spdlog::info("rejoining after step {}", track->step());
    return true;
  }

  // Every agent keeps the whole radio picture (all cuts, all kills): the
  // couplings two UAVs derive from it must agree (planning/radio.h).
  void apply_commands(int step) {
    using formation::dds::CommandKind;
    for (const auto& c : mail_.take_commands(step)) {
      if (c.kind == CommandKind::kKill) {
        if (c.uavs[0] == opt_.id) killed_ = true;
        radio_.kill(c.uavs[0]);
      } else if (c.kind == CommandKind::kCut) {
        radio_.cut(c.uavs[0], c.uavs[1]);
      } else if (c.kind == CommandKind::kRestore) {
        radio_.restore(c.uavs[0], c.uavs[1]);
      } else if (c.kind == CommandKind::kLoss) {
        if (c.uavs.empty()) radio_.set_loss_all(c.value);
        else radio_.set_loss(c.uavs[0], c.uavs[1], c.value);
      }
    }
  }

  // The ground station's threat map replaces the file's, in its order.
  void apply_threats() {
    auto map = mail_.threats_if_changed();
    if (!map) return;
    std::vector<std::pair<int, model::Threat>> ordered;
    for (const auto& m : *map) {
      const auto parsed = formation::dds::from_msg(m);
      if (parsed.threat) ordered.emplace_back(m.order(), *parsed.threat);
    }
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<model::Threat> threats;
    for (auto& [order, threat] : ordered) threats.push_back(std::move(threat));
    planner_.set_threats(std::move(threats));
  }

  // The report fields of a state sample: this UAV's figures so far
  // (planning/telemetry.h) and the transport's, summed by the ground station.
  void fill_report(msg::UavState& m) {
    const planning::Telemetry& t = runner_->telemetry();
    m.role(model::to_string(s_.uavs[planner_.index()].role));
    for (const auto& [other, d] : planner_.heard()) {
      msg::LinkEntry e;
      e.neighbour(other);
      e.distance(d);
      e.usable(true);
      m.links().push_back(e);
    }
    m.received(mail_.received());
    m.round_received(mail_.round_received());
    m.state_received(mail_.state_received());
    m.dropped(dropped_ + rejected_ + exchange_->refused() + t.refused + mail_.refused_commands());
    m.foreign(node_.foreign_samples());
    m.misses(t.misses());
    m.holds(t.holds);
    m.split_shortfalls(t.split_shortfalls);
    m.max_split_shortfall_m(t.max_split_shortfall_m);
    m.mean_age_s(exchange_->mean_age_s());
    m.solve_ms(t.last_solve_ms);
    m.solver_status(t.last_status);
    m.solve_s(t.plan_s);
    m.wait_s(wait_s_ + exchange_->wait_s());
    m.publish_s(exchange_->publish_s());
    m.bytes_sent(exchange_->bytes_sent());
    m.bytes_received(node_.bytes_received());
    m.station_delay_s(station_delay_s_.load());
    m.sent_unix_ns(system_now_ns());
  }

  // Lockstep: the ground station's command writer was alive and is not any
  // more, and nothing came from it for kGroundStationGrace (its steps may
  // legitimately pause while it waits for a slow agent; a writer's liveliness
  // also lapses while this process itself was paused). Real time: it repeats
  // `start` every second, so three seconds of silence is enough (a cut-off
  // station's writer stays "alive" for the participant's lease).
  bool ground_station_lost() {
    const auto silent_for = Clock::now() - mail_.ground_station_heard();
    if (opt_.realtime) return silent_for > std::chrono::seconds(3);
    return command_reader_->ever_alive() && command_reader_->alive_writers() == 0 && silent_for > kGroundStationGrace;
  }
  static constexpr auto kGroundStationGrace = std::chrono::seconds(5);

  Clock::duration silence() const {
    const double s = opt_.realtime ? std::max(1.0, 3.0 * s_.time.dt) : std::max(1.0, opt_.timeout_ms / 1000.0);
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  Clock::time_point round_deadline(int step, int round) const {
    if (!opt_.realtime) return Clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
    // Real time: the exchange must end within 80 % of the period.
    return step_start(step) + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                  0.8 * s_.time.dt * (round + 1) / opt_.rounds));
  }

  // One control step through the round protocol (planning/step_runner.h),
  // then what the agent logs of it.
  bool fly_step(int step) {
    const planning::StepReport& report = runner_->run(step, opt_.rounds);
    // What the radio lost this step (the samples that arrived by now).
    for (int id : report.unheard) dropped_ += exchange_->samples_of_step(id, step);
    int misses = report.state_misses;
    for (const planning::RoundReport& round : report.rounds) {
      misses += round.stale;
      if (round.split_shortfall_m > planning::kShortfallTolerance_m)
        spdlog::warn("step {}: plan misses a collision split row by {:.2f} m", step, round.split_shortfall_m);
      for (const auto& why : round.refusals)
        if (++logged_refusals_ <= 3) spdlog::warn("input refused: {}", why);
    }
    // A miss makes the step differ from the in-process swarm's (lockstep) or
    // flies on older data (real time): said for the first steps it happens
    // in, then only counted (results.json, comms.neighbour_misses).
    if (misses > 0 && ++steps_with_misses_ <= 3) {
      std::string who;
      for (int id : exchange_->late()) who += (who.empty() ? "uav " : ", uav ") + std::to_string(id);
      spdlog::warn("step {}: {} neighbour samples missed their round{}{}{}", step, misses,
                   who.empty() ? "" : " (late: ", who, who.empty() ? "" : ")");
      if (steps_with_misses_ == 3) spdlog::warn("further steps with misses only counted");
    }
    return true;
  }

  model::Scenario s_;
  Options opt_;
  std::atomic<unsigned long long> rejected_{0}, rejected_threats_{0};
  std::atomic<double> station_delay_s_{std::nan("")};
  planning::Radio radio_;
  // Declared before the node: DDS threads write into it until the node is gone.
  agent::Mailbox mail_;
  Clock::time_point joined_ = Clock::now();  // just before the participant is made
  formation::dds::Node node_;
  planning::LocalPlanner planner_;
  // After the node: its writers and readers go before the participant.
  std::unique_ptr<agent::DdsExchange> exchange_;
  std::unique_ptr<planning::StepRunner> runner_;
  formation::dds::Reader<msg::Command>* command_reader_ = nullptr;
  formation::dds::Reader<msg::Threat>* threat_reader_ = nullptr;
  std::set<int> members_;  // of the assignment in force (every UAV of the file at first)
  bool ground_station_away_ = false;
  int first_step_ = 0;
  bool killed_ = false;
  long long epoch_ns_ = 0;
  int steps_with_misses_ = 0;
  unsigned long long dropped_ = 0, logged_refusals_ = 0;
  double wait_s_ = 0;  // waiting for the ground station's steps (the exchange counts its own)
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One UAV of the formation: local solver + DDS exchange"};
  Options opt;
  bool lockstep = false;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--id", opt.id, "this UAV's id in the scenario")
      ->transform(formation::dds::decimal_integer())
      ->required();
  auto* ls = app.add_flag("--lockstep", lockstep, "the ground station drives time (default)");
  app.add_flag("--realtime", opt.realtime, "run on the wall clock with period dt")->excludes(ls);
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
  app.add_option("--rounds", opt.rounds, "exchange rounds per control step")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, 50));
  app.add_flag("--rejoin", opt.rejoin,
               "restarted mid-mission: take the clock, threat map, assignment and this UAV's last state from the "
               "ground station and fly on");
  app.add_option("--timeout-ms", opt.timeout_ms, "lockstep: wait per round before falling back")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, 600000));
  app.add_option("--join-timeout-s", opt.join_timeout_s,
                 "wait this long for every peer to be discovered at start, else exit 1 (default 60)")
      ->envname("FORMATION_JOIN_TIMEOUT_S")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, 3600));
  std::string mission;
  app.add_option("--mission", mission,
                 "the mission's identity, 1-16 hex digits (default: derived from the scenario file's bytes); "
                 "samples of another mission are refused");
  std::string keystore;
  formation::dds::add_security_option(app, keystore);
  app.add_option("--clock-offset-ms", opt.clock_offset_ms,
                 "fault injection: this agent's clock reads this much ahead of the system clock (negative: behind)")
      ->check(CLI::Range(-3.6e6, 3.6e6));
  bool check_only = false;
  app.add_flag("--check", check_only, "only check the scenario, the id and the keystore, start nothing");
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("uav " + std::to_string(opt.id), log_level);
  if (!formation::dds::load_security_option(keystore, "uav" + std::to_string(opt.id), opt.security)) return 2;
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
  formation::model::Scenario scenario;
  try {
    scenario = formation::model::load_scenario(opt.scenario);
  } catch (const formation::model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (scenario.uav_index(opt.id) < 0) {
    spdlog::error("{}: uavs: no UAV with id {}", opt.scenario, opt.id);
    return 2;
  }
  if (check_only) return 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    // A participant whose security handshakes stalled is replaced, a few
    // times at most, while the mission has not started (UavAgent::wait_for_peers).
    for (int attempt = 1;; ++attempt) {
      UavAgent agent(scenario, opt);
      const int rc = agent.run();
      formation::dds::exit_code_if_leaving_hangs(rc == UavAgent::kJoinAgain ? 1 : rc);
      if (rc != UavAgent::kJoinAgain) return rc;
      if (attempt == 6) {
        spdlog::error("DDS Security: not every peer matched in {} attempts", attempt);
        return 1;
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
