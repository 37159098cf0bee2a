#include "uav_agent.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "formation/dds/conversions.h"
#include "formation/dds/qos_file.h"
#include "formation/model/vehicle.h"
#include "formation/mission/assignment.h"

namespace formation::agent {

UavAgent::UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted)
    : UavAgent(scenario, options, interrupted,
               std::make_unique<formation::dds::Node>("uav" + std::to_string(options.id), options.qos, options.domain,
                                                      options.mission, options.transport, options.security,
                                                      options.naming),
               nullptr, nullptr) {}

UavAgent::UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted,
                   formation::dds::Node& node, SharedInbox& inbox)
    : UavAgent(scenario, options, interrupted, std::unique_ptr<formation::dds::Node>(), &node, &inbox) {}

UavAgent::UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted,
                   std::unique_ptr<formation::dds::Node> own, formation::dds::Node* shared, SharedInbox* inbox)
    : s_(scenario), opt_(options), interrupted_(interrupted), radio_(scenario.safety.comm_range, scenario.links.loss, scenario.links.seed),
      mail_(planning::state_steps(scenario.time.horizon)), own_node_(std::move(own)), node_(shared ? *shared : *own_node_),
      planner_(scenario, options.id, planner_settings(scenario)) {
  const int id = options.id;
  for (const auto& uav : s_.uavs) members_.insert(uav.id);
  for (const auto& pair : s_.links.pairs) radio_.set_loss(pair.a, pair.b, pair.loss);
  node_.set_minimum_deadline(3.0 * s_.time.dt);
  // One agent in its process reads through an inbox of its own.
  if (!inbox) own_inbox_ = std::make_unique<SharedInbox>(node_, s_, std::vector<int>{id});
  exchange_ = std::make_unique<DdsExchange>(
      node_, mail_, s_, id, [this](int step, int round) { return round_deadline(step, round); }, silence(),
      inbox ? *inbox : *own_inbox_);
  if (own_inbox_) own_inbox_->open();
  exchange_->decorate_states([this](msg::UavState& m) { fill_report(m); });
  runner_ = std::make_unique<planning::StepRunner>(planner_, *exchange_, radio_);
  threat_reader_ = node_.reader(formation::dds::threat_topic(), [this](const msg::Threat& m) { on_threat(m); });
  command_reader_ = node_.reader(formation::dds::command_topic(), [this](const msg::Command& c) {
    note_station_clock(c);
    mail_.put_command(c);
  });
  if (options.rejoin) track_reader_ = node_.reader(formation::dds::track_topic(), [this](const msg::UavState& m) { on_track(m); });
}

void UavAgent::on_track(const msg::UavState& m) {
  if (m.id() == opt_.id && formation::dds::check_uav_state(m, opt_.id).empty()) mail_.put_track(m);
}

void UavAgent::on_threat(const msg::Threat& m) {
  const auto parsed = formation::dds::from_msg(m);
  if (!parsed.threat) {
    // Said a few times, then only counted: a flood must not flood the log.
    if (++rejected_threats_ <= 3)
      spdlog::warn("threat sample refused: {}{}", parsed.error,
                   rejected_threats_ == 3 ? " (further refusals only counted)" : "");
    ++rejected_;
    return;
  }
  mail_.put_threat(m, std::move(*parsed.threat));
}

// A step held up by the threat map for kStallReport, though the station
// sends it again every second: this reader stopped receiving the station's
// samples. Fast DDS 2.9.1 does that, rarely, to a threat reader that also
// takes a rogue writer's samples of the same instance (a reliable reader
// that never completes one sample holds back all that writer's later
// ones). A new reader gets the latched map afresh; tried again every
// kStallReport while the step stays closed.
void UavAgent::renew_threat_reader_if_stalled(int step, Clock::time_point waiting_since, int& renewed) {
  if (!mail_.waiting_for_threats(step) || Clock::now() - waiting_since < kStallReport * (renewed + 1)) return;
  ++renewed;
  ++threat_renewals_;
  spdlog::warn("step {}: no sample of the threat map it needs in {} s; reading the threats topic afresh", step,
               std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - waiting_since).count());
  threat_reader_ =
      node_.replace_reader(threat_reader_, formation::dds::threat_topic(), [this](const msg::Threat& m) { on_threat(m); });
}

int UavAgent::run() {
  if (!opt_.rejoin) {
    const Joined joined = wait_for_peers();
    if (joined == Joined::kStalled) return kJoinAgain;
    if (joined == Joined::kFailed) return interrupted_ ? 130 : 1;
  } else if (!rejoin()) {
    return interrupted_ ? 130 : 1;
  }
  const int steps = s_.time.steps();
  for (int step = first_step_; step < steps; ++step) {
    if (interrupted_) return 130;
    const auto wait_start = Clock::now();
    if (opt_.realtime) {
      std::this_thread::sleep_until(step_start(step));
      if (mail_.stopped()) return 0;
      note_ground_station();
      send_reports_asked_for();
    } else {
      // The ground station drives time; it may have stopped (end or
      // Ctrl-C), or be gone for good (silent and its writer not alive).
      // Lost is judged over this loop's own polls: a poll that comes
      // late (this process was paused) starts the judgement afresh.
      const auto silent_since = Clock::now();
      auto last_poll = silent_since;
      Clock::duration lost_for{};
      bool said = false;
      int renewed = 0;
      while (!mail_.wait_for_step(step, Clock::now() + std::chrono::milliseconds(200))) {
        if (mail_.stopped() || interrupted_) return mail_.stopped() ? 0 : 130;
        const auto now = Clock::now();
        if (!said && now - silent_since > kStallReport) {
          said = true;
          spdlog::warn("step {} not open after {} s: waiting for {}", step,
                       std::chrono::duration_cast<std::chrono::seconds>(kStallReport).count(), mail_.step_wait(step));
        }
        renew_threat_reader_if_stalled(step, silent_since, renewed);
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
  wait_for_stop();
  return 0;
}

// The station stops the mission once it holds every last report. Until
// then this agent stays: a writer deleted takes its unacknowledged samples
// with it, and nothing follows the last report to repair its loss.
void UavAgent::wait_for_stop() {
  const auto end = Clock::now() + kStopPatience;
  while (!mail_.stopped() && !interrupted_ && !ground_station_lost() && Clock::now() < end) {
    send_reports_asked_for();  // a resumed station may still lack some
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

planning::PlannerSettings UavAgent::planner_settings(const model::Scenario& s) {
  planning::PlannerSettings settings;
  settings.solver = planning::solver_settings_for(s);
  return settings;
}

// This machine's system clock (shifted by --clock-offset-ms, the fault
// injection of a clock that is not synchronised).
std::chrono::system_clock::time_point UavAgent::system_now() const {
  return std::chrono::system_clock::now() + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                 std::chrono::duration<double, std::milli>(opt_.clock_offset_ms));
}

long long UavAgent::system_now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(system_now().time_since_epoch()).count();
}

// The smallest (receipt − sending) over the station's commands: this
// clock's offset to the station's plus the one-way delay. The station
// pairs it with the same from the other way (its receipt of this agent's
// states) for the offset (docs/deployment.md, "Clocks").
void UavAgent::note_station_clock(const msg::Command& c) {
  if (c.sent_unix_ns() <= 0) return;
  const double d = static_cast<double>(system_now_ns() - c.sent_unix_ns()) * 1e-9;
  double seen = station_delay_s_.load();
  while ((std::isnan(seen) || d < seen) && !station_delay_s_.compare_exchange_weak(seen, d)) {
  }
}

// Real time: step k starts at the ground station's epoch + k dt of the
// system clock (shared across machines when their clocks are synchronised).
UavAgent::Clock::time_point UavAgent::step_start(int step) const {
  const auto sys_now = system_now();
  const auto start = std::chrono::system_clock::time_point(std::chrono::nanoseconds(epoch_ns_)) +
                     std::chrono::duration_cast<std::chrono::system_clock::duration>(
                         std::chrono::duration<double>(step * s_.time.dt));
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(start - sys_now);
}

// What a join still waits for, for its timeout's warning: the peers not
// matched both ways, and the ground station's side.
std::string UavAgent::join_missing() const {
  std::string out;
  const std::vector<int> peers = exchange_->peers_unmatched();
  if (!peers.empty()) {
    out = "UAVs";
    for (size_t i = 0; i < peers.size() && i < 12; ++i) out += (i ? ", " : " ") + std::to_string(peers[i]);
    if (peers.size() > 12) out += " and " + std::to_string(peers.size() - 12) + " more";
    out += " not matched both ways";
  }
  const auto station = [&out](const std::string& what) { out += (out.empty() ? "" : "; ") + what; };
  if (command_reader_->matched() < 1) station("no ground station's commands matched");
  else if (!exchange_->state_read_by(command_reader_->writer_participants()))
    station("the ground station does not read this UAV's state yet");
  if (threat_reader_->matched() < 1) station("no ground station's threats matched");
  return out.empty() ? "every peer matched at the last check" : out;
}

UavAgent::Joined UavAgent::wait_for_peers() {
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
    // And the station reads this UAV's state (the station: the participant
    // that writes the commands).
    if (command_reader_->matched() < 1 || threat_reader_->matched() < 1 ||
        !exchange_->state_read_by(command_reader_->writer_participants()))
      --matched;
    return matched;
  };
  bool all_participants = false;
  const auto say_participants = [&] {
    // The other n - 1 agents and the ground station.
    // (Agents that share a participant cannot tell how many others there are.)
    if (all_participants || !own_node_ || node_.mission_participants() < n) return;
    all_participants = true;
    spdlog::info("all {} participants discovered {:.2f} s after joining", n, seconds_since(joined_));
  };
  while (peers_matched() < n) {
    say_participants();
    if (Clock::now() > deadline || interrupted_ || mail_.stopped()) {
      spdlog::warn("peers not discovered within {} s (--join-timeout-s): {}", opt_.join_timeout_s, join_missing());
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
  std::optional<Clock::time_point> step_0_opened;
  bool said = false;
  int renewed = 0;
  while (true) {
    if (interrupted_) return Joined::kFailed;
    if (Clock::now() > deadline || mail_.stopped()) {
      spdlog::warn("the mission {} before this UAV could fly step 0: it was waiting for {}",
                   mail_.stopped() ? "stopped" : "did not start within --join-timeout-s",
                   opt_.realtime ? std::string("the ground station's start") : mail_.step_wait(0));
      return Joined::kFailed;
    }
    // Step 0 opened, yet not this UAV's: say what it lacks.
    if (!opt_.realtime && !step_0_opened && mail_.latest_step() >= 0) step_0_opened = Clock::now();
    if (!said && step_0_opened && Clock::now() - *step_0_opened > kStallReport) {
      said = true;
      spdlog::warn("step 0 opened but not here after {} s: waiting for {}",
                   std::chrono::duration_cast<std::chrono::seconds>(kStallReport).count(), mail_.step_wait(0));
    }
    if (step_0_opened) renew_threat_reader_if_stalled(0, *step_0_opened, renewed);
    // Before the start it has sent no command yet: only its writer's
    // liveliness says it went away.
    if (command_reader_->lapsed_after(mail_.ground_station_heard())) {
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
int UavAgent::catch_up(int step) {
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
// computes the same formation from its members (mission/assignment.h).
void UavAgent::apply_assignment() {
  const auto a = mail_.assignment();
  if (a.epoch <= planner_.epoch()) return;
  members_ = std::set<int>(a.members.begin(), a.members.end());
  planner_.set_assignment(mission::assign(s_, members_, a.epoch));
}

// Real time: a lost ground station does not stop the formation; it flies
// on with the last threat map and takes up the station's commands again
// when it is back (said once each way).
// A resumed ground station asks for the reports it missed, a window at a
// time, until it holds them all.
void UavAgent::send_reports_asked_for() {
  for (int first : mail_.take_replays()) {
    const int sent = exchange_->send_reports_again(first);
    spdlog::info("the ground station asked for the reports from step {}: {} sent again", first, sent);
  }
}

void UavAgent::note_ground_station() {
  const bool lost = ground_station_lost();
  if (lost != ground_station_away_)
    spdlog::info("ground station {}; {}", lost ? "lost" : "back",
                 lost ? "flying on with the last threat map" : "following its commands again");
  ground_station_away_ = lost;
}

// A restarted agent: the mission's clock (the start epoch or the step
// opened), the threat map and the assignment from the transient-local
// topics, and its own last state from the ground station's track.
bool UavAgent::rejoin() {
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
      if (Clock::now() > deadline || interrupted_ || mail_.stopped()) {
        spdlog::warn("--rejoin: the ground station opened no step within 30 s");
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // The track is latched (the ground station's last report of this UAV);
  // a reader that matched without it is made afresh every 5 s, as the
  // threat reader is (a late joiner's history can be missed).
  std::optional<msg::UavState> track;
  for (int renewed = 0; !track && Clock::now() < deadline && !interrupted_ && !mail_.stopped(); ++renewed) {
    if (renewed > 0) {
      spdlog::warn("--rejoin: no track of this UAV in {} s; reading the tracks topic afresh", 5 * renewed);
      track_reader_ = node_.replace_reader(track_reader_, formation::dds::track_topic(),
                                           [this](const msg::UavState& m) { on_track(m); });
    }
    track = mail_.wait_for_track(std::min(deadline, Clock::now() + std::chrono::seconds(5)));
  }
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
// couplings two UAVs derive from it must agree (mission/radio.h).
void UavAgent::apply_commands(int step) {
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
void UavAgent::apply_threats() {
  if (auto map = mail_.threats_if_changed()) planner_.set_threats(std::move(*map));
}

// The report fields of a state sample: this UAV's figures so far
// (planning/telemetry.h) and the transport's, summed by the ground station.
void UavAgent::fill_report(msg::UavState& m) {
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
  m.dropped(dropped_ + rejected_ + exchange_->refused() + t.refused + mail_.refused_commands() +
            (opt_.reports_node_counters ? node_.misattributed_samples() : 0));
  m.foreign(opt_.reports_node_counters ? node_.foreign_samples() : 0);
  m.planning(formation::dds::to_msg(t));
  m.mean_age_s(exchange_->mean_age_s());
  m.wait_s(wait_s_ + exchange_->wait_s());
  m.publish_s(exchange_->publish_s());
  m.bytes_sent(exchange_->bytes_sent());
  m.bytes_received(opt_.reports_node_counters ? node_.bytes_received() : 0);
  m.station_delay_s(station_delay_s_.load());
  m.sent_unix_ns(system_now_ns());
}

// Lockstep: the ground station's command writer was alive and is not any
// more, and nothing came from it for kGroundStationGrace (its steps may
// legitimately pause while it waits for a slow agent; a writer's liveliness
// also lapses while this process itself was paused). Real time: it repeats
// `start` every second, so three seconds of silence is enough (a cut-off
// station's writer stays "alive" for the participant's lease).
bool UavAgent::ground_station_lost() {
  const auto silent_for = Clock::now() - mail_.ground_station_heard();
  if (opt_.realtime) return silent_for > std::chrono::seconds(3);
  return command_reader_->lapsed_after(mail_.ground_station_heard()) && silent_for > kGroundStationGrace;
}

UavAgent::Clock::duration UavAgent::silence() const {
  const double s = opt_.realtime ? std::max(1.0, 3.0 * s_.time.dt) : std::max(1.0, opt_.timeout_ms / 1000.0);
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

UavAgent::Clock::time_point UavAgent::round_deadline(int step, int round) const {
  if (!opt_.realtime) return Clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
  // Real time: the exchange must end within 80 % of the period.
  return step_start(step) + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                0.8 * s_.time.dt * (round + 1) / opt_.rounds));
}

// One control step through the round protocol (planning/step_runner.h),
// then what the agent logs of it.
bool UavAgent::fly_step(int step) {
  const planning::StepReport& report = runner_->run(step, opt_.round_limits());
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

}  // namespace formation::agent
