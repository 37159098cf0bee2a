#pragma once
// The ground station: it publishes the threat map, drives simulated time in
// lockstep (or gives the start epoch and observes in real time), applies
// operator commands, logs every UAV's reported state and the formation's
// connectivity, and writes the run's output directory. Its parts: the
// start gate (start_gate.h), the report collector (report_collector.h),
// the command scheduler (command_scheduler.cpp), the dashboard feed
// (station_dashboard.cpp) and the results writer (results_writer.cpp,
// comms_totals.h). main.cpp is the command line.

#include <atomic>
#include <chrono>
#include <istream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dashboard.h"
#include "foxglove_bridge.h"
#include "formation.h"
#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_timeline.h"
#include "formation/mission/fault_state.h"
#include "operator_commands.h"
#include "report_collector.h"
#include "journal.h"
#include "station_record.h"

namespace formation::ground_station {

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
  formation::dds::Naming naming = formation::dds::Naming::kFormation;  // names on the wire (dds/naming.h)
  bool dashboard = true;
  DashboardOptions dashboard_options;
  // The Foxglove WebSocket bridge (foxglove_bridge.h): off unless a port is
  // given; the dashboard's host and secret.
  bool foxglove = false;
  FoxgloveOptions foxglove_options;
  // Real time: take over the running mission whose station stopped
  // (OUTDIR's station.json, trajectory.csv and events.csv; resume.cpp).
  bool resume = false;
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

class GroundStation {
 public:
  using Clock = std::chrono::steady_clock;
  GroundStation(const model::Scenario& s, const Options& opt, const std::atomic<bool>& interrupted);

  // A file is read at once; stdin on its own thread, so that a silent
  // terminal never blocks the clock. std::getline cannot be interrupted, so
  // that thread is detached and shares the queue, which outlives the station.
  void read_commands_from(std::istream& in, bool follow);

  int run();

  // How a resumed station took its mission back (results.json "resumed").
  struct Resumption {
    int at_step = 0;      // the first step this station collected
    int from_step = 0;    // the first step some UAV had no row of when it started
    int rows_at_start = 0;
    int rows_recovered = 0;  // rows of steps before at_step logged from reports sent again
    int asks = 0;            // "replay" commands sent
  };

 private:
  // Reports of a step outstanding this long: its command and map go again.
  static constexpr auto kResendAfter = std::chrono::seconds(1);
  static bool valid(const msg::UavState& m, int id) { return formation::dds::check_uav_state(m, id).empty(); }

  // A command to every agent, with the threat-map revision and the
  // assignment in force.
  void command(formation::dds::CommandKind kind, int step, std::vector<int> uavs = {}, long long epoch_ns = 0,
               double value = 0);

  // A change of membership (a kill, a UAV lost or back): the new epoch to
  // every agent, from this step on, and into the logs.
  void announce_assignment(int step, double t, const std::string& cause);

  // Every threat of the current map, as revision `revision_`.
  void publish_threat_map(double t);
  // A threat whose window opened or closed since the last step is
  // republished so listeners see its `active` flag change.
  void publish_threat_changes(double t);
  // The map's samples of the current revision again, unchanged. A reliable
  // writer's sample can still be pushed out of a busy reader's history
  // before it is taken, by newer samples on its instance from anyone (an
  // insider's flood on slot 0); the copy heals that, and is harmless to a
  // reader that holds the revision already.
  void send_threat_map_again();

  // The operator's lines since the last step and the scenario's faults,
  // applied when due (`at T`, or the next step), each with its outcome in
  // events.csv; then the changes of membership they and the last step's
  // reports made (command_scheduler.cpp).
  void apply_due_commands(int step, double t);
  void take_operator_lines(int step, double t);
  // One due command: its effect on `next` (the threat map) or the faults,
  // and the command to the agents. Throws OperatorCommandError to refuse.
  void apply_command(const OperatorCommand& c, int step, double t, model::Scenario& next,
                     const std::map<int, Eigen::Vector3d>& flying, bool& threats_changed, std::string& reconfigured_by);

  // A line typed into the dashboard: queued like a line of stdin (so that
  // a refusal is logged in events.csv the same way); the parser's refusal
  // is also returned at once for the page.
  std::string from_dashboard(const std::string& line);

  // What the dashboard's page needs once: names, limits, the map's extent.
  nlohmann::json dashboard_scenario() const;

  // The step just collected, for the page: positions, links and their
  // state, the threats in force, jammed sectors, the latest events.
  void publish_dashboard(int step, double t, Clock::time_point start, bool finished);

  // The links in range between the alive UAVs of the step just collected
  // (indices into step_rows_), with their state: "cut" by the operator,
  // "stretched" beyond the link limit, else "ok". The dashboard's and the
  // Foxglove bridge's.
  struct StepLink {
    size_t a, b;
    const char* state;
  };
  std::vector<StepLink> step_links() const;

  // The Foxglove bridge: its channels made at start, then each step
  // collected (station_foxglove.cpp).
  void start_foxglove();
  void publish_foxglove(double t);

  // events.csv's source of a command from `where`.
  static std::string source_of(const std::string& where);

  static void refuse_unless(const std::string& refusal);

  void refuse(int step, double t, const std::string& source, const std::string& line, const std::string& why);

  // A trajectory row from a UAV's report of the step at time t.
  model::TrajectoryRow row_of(const msg::UavState& m, const model::UavSpec& uav, double t) const;

  // Whether a lost UAV sent a sample of its own since it was lost.
  bool heard_since_lost(int id, const ReportCollector::View& heard) const;

  // Not waited for: its state writer lost liveliness and none of its
  // reports came for a second (liveliness alone also lapses for a writer on
  // its topic that is not its agent's, or while this process was paused).
  bool silent(int id, const ReportCollector::View& heard) const;

  // Returns false when interrupted before the step's reports were in: the
  // step is not counted as flown, and nobody is marked lost for it.
  bool collect_step(int step, double t);
  // Rows of reports that came after their step was collected.
  std::vector<model::TrajectoryRow> log_late(const std::map<int, std::map<int, msg::UavState>>& late);

  // An event into events_ and onto disk at once (the event journal).
  void log_event(mission::MissionEvent event);

  // --resume (resume.cpp): the record, the rows and the events the
  // station before left, its decisions replayed without a sample sent;
  // the step to go on from, or nullopt with the error said.
  std::optional<int> resume();
  // The steps 0 .. `until` − 1 as the station before flew them, from its
  // events: the operator's commands and the UAVs lost and back at the step
  // they took effect, the scenario's faults and threat windows as due.
  void replay_decisions(const std::vector<mission::MissionEvent>& events, int until);
  // Asks the agents for the reports of the first step below `step` − 1
  // that some UAV has no row of (a window of them at a time, each window a
  // few times at most); false when none is missing.
  bool ask_for_missing_reports(int step);

  // Writes the logs and results.json; false when the flight broke a safety
  // figure (results_writer.cpp).
  bool write_results(int completed, double wall);
  nlohmann::json fault_figures() const;
  void write_logs(const nlohmann::json& results) const;
  void write_logs_after_verdict() const;  // trajectory, connectivity, events, links, the report

  Options opt_;
  model::ScenarioTimeline timeline_;
  const std::atomic<bool>& interrupted_;
  // The collector outlives the node: DDS threads write into it until the node is gone.
  ReportCollector reports_;
  std::atomic<unsigned long long> rejected_{0};
  std::shared_ptr<CommandQueue> queue_ = std::make_shared<CommandQueue>();
  formation::dds::Node node_;
  std::unique_ptr<formation::dds::Writer<msg::Command>> commands_;
  std::unique_ptr<formation::dds::Writer<msg::Threat>> threats_;
  std::unique_ptr<formation::dds::Writer<msg::ConnectivityReport>> connectivity_;
  std::unique_ptr<formation::dds::Writer<msg::UavState>> tracks_;
  long long epoch_ns_ = 0;
  formation::dds::Reader<msg::UavState>* states_ = nullptr;
  std::set<int> uav_ids_;  // of the scenario file (a reconfiguration keeps them)
  std::vector<OperatorCommand> scheduled_;
  std::vector<mission::MissionEvent> events_;
  std::map<std::string, bool> was_active_;
  std::vector<msg::Threat> map_samples_;  // the current revision, as sent
  int resends_ = 0;                       // times the step's command and map went out again
  // collect_step's judgements of silence: the last one, and since when this
  // process has run without a gap (silent()).
  Clock::time_point judged_at_{}, awake_since_{};
  std::vector<model::TrajectoryRow> rows_;
  std::map<int, msg::UavState> last_;
  struct LinkUse {
    double t;
    int id, neighbour;
    double distance;
  };
  std::vector<LinkUse> links_;  // whose data each agent used, per step
  model::SolverStats solver_;
  mission::FaultState faults_;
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
  Journal trajectory_journal_;                   // trajectory.csv as the mission flies
  Journal event_journal_;                        // events.csv as the mission flies
  bool replaying_ = false;                       // resume(): decisions only, no sample written
  int first_step_ = 0;                           // the first step this station collects
  std::optional<Resumption> resumed_;
  std::map<int, int> replay_asks_;               // first step of a window → times asked
  std::atomic<int> dashboard_commands_{0};
  struct FoxgloveChannels {
    std::map<int, int> pose;  // UAV id -> channel
    int formation = 0, links = 0, threats = 0, events = 0;
  } foxglove_channels_;
  std::string foxglove_threats_;  // the active threats last published
  size_t foxglove_events_sent_ = 0;
  std::unique_ptr<FoxgloveBridge> foxglove_;
  // Last: its server threads call into the members above, so it goes first.
  std::unique_ptr<Dashboard> dashboard_;
};

}  // namespace formation::ground_station
