#pragma once
// One UAV of the formation as its own process. The distributed method is
// the transport-free step protocol (common/planning/step_runner.h): this
// agent runs it over Fast DDS (dds_exchange.h), keeps the clock (lockstep
// or real time) and applies the ground station's threat map and commands
// (step, stop, kill, cut, restore, loss, assign). docs/distributed.md
// describes the protocol; main.cpp is the command line.

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "dds_exchange.h"
#include "formation.h"
#include "formation/dds/node.h"
#include "formation/planning/round_residual.h"
#include "formation/dds/security.h"
#include "formation/model/scenario.h"
#include "formation/planning/local_planner.h"
#include "formation/mission/radio.h"
#include "formation/planning/step_runner.h"
#include "mailbox.h"

namespace formation::agent {

struct Options {
  std::string scenario;
  int id = 0;
  bool realtime = false;
  int domain = 0;
  std::string qos;  // --qos, else dds::default_qos_file()
  int rounds = 3;  // exchange rounds per step: exactly these, or at most these when until_settled
  // Rounds stop once this UAV and the neighbours it reads settled
  // (planning/round_residual.h).
  bool until_settled = false;
  planning::RoundLimits round_limits() const {
    return until_settled ? planning::RoundLimits::settling(1, rounds) : planning::RoundLimits::fixed(rounds);
  }
  int timeout_ms = 2000;
  int join_timeout_s = 60;  // discovery: every peer matched within this, or exit 1
  bool rejoin = false;
  formation::dds::Transport transport = formation::dds::Transport::kDefault;
  formation::dds::MissionId mission = 0;
  std::optional<formation::dds::Credentials> security;
  formation::dds::Naming naming = formation::dds::Naming::kFormation;  // names on the wire (dds/naming.h)
  double clock_offset_ms = 0;  // fault injection: this agent's clock is off by this much
  // The node's counters (bytes taken, samples of other missions refused)
  // go into this agent's reports: of the agents sharing a node only one
  // says them, so the ground station's sums count each sample once.
  bool reports_node_counters = true;
};

class UavAgent {
 public:
  using Clock = std::chrono::steady_clock;
  // An agent with its own DDS participant (one UAV per process, the
  // deployment on vehicles).
  UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted);
  // An agent on a participant it shares with other agents of this process
  // (simulation: uav_agent --ids). `node` outlives the agent's readers'
  // callbacks: delete it before the agent.
  UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted,
           formation::dds::Node& node, SharedInbox& inbox);

  // run()'s code for "join again with a new participant" (see wait_for_peers).
  static constexpr int kJoinAgain = -1;

  int run();

 private:
  UavAgent(const model::Scenario& scenario, const Options& options, const std::atomic<bool>& interrupted,
           std::unique_ptr<formation::dds::Node> own, formation::dds::Node* shared, SharedInbox* inbox);
  static planning::PlannerSettings planner_settings(const model::Scenario& s);

  // This machine's system clock (shifted by --clock-offset-ms, the fault
  // injection of a clock that is not synchronised).
  std::chrono::system_clock::time_point system_now() const;
  long long system_now_ns() const;
  // The smallest (receipt − sending) over the station's commands: this
  // clock's offset to the station's plus the one-way delay. The station
  // pairs it with the same from the other way (its receipt of this agent's
  // states) for the offset (docs/deployment.md, "Clocks").
  void note_station_clock(const msg::Command& c);

  // Real time: step k starts at the ground station's epoch + k dt of the
  // system clock (shared across machines when their clocks are synchronised).
  Clock::time_point step_start(int step) const;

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
  Joined wait_for_peers();
  std::string join_missing() const;

  // The step the mission is at: in lockstep the newest the ground station
  // opened, in real time the wall clock's. Steps in between are flown
  // blind: the first control of the plan, as the autopilot would have kept
  // doing; nothing is published for them (the ground station logged them
  // without this UAV).
  int catch_up(int step);

  // The newest assignment the ground station announced: every agent
  // computes the same formation from its members (mission/assignment.h).
  void apply_assignment();

  // Real time: a lost ground station does not stop the formation; it flies
  // on with the last threat map and takes up the station's commands again
  // when it is back (said once each way).
  void note_ground_station();
  void send_reports_asked_for();

  // A restarted agent: the mission's clock (the start epoch or the step
  // opened), the threat map and the assignment from the transient-local
  // topics, and its own last state from the ground station's track.
  bool rejoin();

  // Every agent keeps the whole radio picture (all cuts, all kills): the
  // couplings two UAVs derive from it must agree (mission/radio.h).
  void apply_commands(int step);

  // The ground station's threat map replaces the file's, in its order.
  void apply_threats();

  // The report fields of a state sample: this UAV's figures so far
  // (planning/telemetry.h) and the transport's, summed by the ground station.
  void fill_report(msg::UavState& m);

  // Lockstep: the ground station's command writer was alive and is not any
  // more, and nothing came from it for kGroundStationGrace (its steps may
  // legitimately pause while it waits for a slow agent; a writer's liveliness
  // also lapses while this process itself was paused). Real time: it repeats
  // `start` every second, so three seconds of silence is enough (a cut-off
  // station's writer stays "alive" for the participant's lease).
  bool ground_station_lost();
  static constexpr auto kGroundStationGrace = std::chrono::seconds(5);
  // A step that has not opened for this long is said, with what it waits for.
  static constexpr auto kStallReport = std::chrono::seconds(5);
  // After the last step: waits for the station's stop, kStopPatience at most.
  void wait_for_stop();
  static constexpr auto kStopPatience = std::chrono::seconds(15);

  Clock::duration silence() const;
  // A threat sample: checked, then held by the mailbox (or refused, counted).
  void on_threat(const msg::Threat& m);
  // `step` has waited since `waiting_since` for a threat map that does not
  // come: a new threat reader, at most once per kStallReport (`renewed`
  // counts this wait's).
  void renew_threat_reader_if_stalled(int step, Clock::time_point waiting_since, int& renewed);
  // A track sample (--rejoin): this UAV's last state as the ground station logged it.
  void on_track(const msg::UavState& m);

  Clock::time_point round_deadline(int step, int round) const;

  // One control step through the round protocol (planning/step_runner.h),
  // then what the agent logs of it.
  bool fly_step(int step);

  model::Scenario s_;
  Options opt_;
  const std::atomic<bool>& interrupted_;
  std::atomic<unsigned long long> rejected_{0}, rejected_threats_{0};
  int threat_renewals_ = 0;  // threat readers made afresh (renew_threat_reader_if_stalled)
  std::atomic<double> station_delay_s_{std::nan("")};
  mission::Radio radio_;
  // Declared before the node: DDS threads write into it until the node is gone.
  Mailbox mail_;
  Clock::time_point joined_ = Clock::now();  // just before the participant is made
  // One agent in its process: its readers' callbacks run into it until the node is gone.
  std::unique_ptr<SharedInbox> own_inbox_;
  std::unique_ptr<formation::dds::Node> own_node_;  // none when the participant is shared
  formation::dds::Node& node_;
  planning::LocalPlanner planner_;
  // After the node: its writers and readers go before the participant.
  std::unique_ptr<DdsExchange> exchange_;
  std::unique_ptr<planning::StepRunner> runner_;
  formation::dds::Reader<msg::Command>* command_reader_ = nullptr;
  formation::dds::Reader<msg::Threat>* threat_reader_ = nullptr;
  formation::dds::Reader<msg::UavState>* track_reader_ = nullptr;  // --rejoin only
  std::set<int> members_;  // of the assignment in force (every UAV of the file at first)
  bool ground_station_away_ = false;
  int first_step_ = 0;
  bool killed_ = false;
  long long epoch_ns_ = 0;
  int steps_with_misses_ = 0;
  unsigned long long dropped_ = 0, logged_refusals_ = 0;
  double wait_s_ = 0;  // waiting for the ground station's steps (the exchange counts its own)
};

}  // namespace formation::agent
