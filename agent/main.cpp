// uav_agent --scenario FILE --id K [--lockstep | --realtime]
//
// One UAV of the formation as its own process (uav_agent.h).
// Exit codes: 0 done (or killed by command), 2 bad input, 1 failure.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>

#include "formation/dds/command_line.h"
#include "formation/dds/domain_ports.h"
#include "formation/log/log.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/wire_bounds.h"
#include "uav_agent.h"

namespace {

using formation::agent::Options;
using formation::agent::UavAgent;

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

// The command line as typed.
struct CommandLine {
  Options agent;
  formation::dds::ParticipantOptions participant;
  bool lockstep = false, check_only = false;
  std::string log_level = "info";
};

void add_options(CLI::App& app, CommandLine& cli) {
  Options& opt = cli.agent;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--id", opt.id, "this UAV's id in the scenario")->transform(formation::dds::decimal_integer())->required();
  auto* ls = app.add_flag("--lockstep", cli.lockstep, "the ground station drives time (default)");
  app.add_flag("--realtime", opt.realtime, "run on the wall clock with period dt")->excludes(ls);
  formation::dds::add_participant_options(app, cli.participant, "samples of another mission are refused");
  auto* fixed = app.add_option("--rounds", opt.rounds, "exactly this many exchange rounds per control step")
                    ->transform(formation::dds::decimal_integer())
                    ->check(CLI::Range(1, formation::planning::kMaxRounds));
  app.add_option_function<int>(
         "--max-rounds",
         [&opt](int m) {
           opt.rounds = m;
           opt.until_settled = true;
         },
         "exchange rounds until this UAV and its neighbours settled, at most this many")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(1, formation::planning::kMaxRounds))
      ->excludes(fixed);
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
  app.add_option("--clock-offset-ms", opt.clock_offset_ms,
                 "fault injection: this agent's clock reads this much ahead of the system clock (negative: behind)")
      ->check(CLI::Range(-3.6e6, 3.6e6));
  app.add_flag("--check", cli.check_only, "only check the scenario, the id and the keystore, start nothing");
  formation::log::add_log_level_option(app, cli.log_level);
  formation::log::add_version_flag(app);
}

// A participant whose security handshakes stalled is replaced, a few times
// at most, while the mission has not started (UavAgent::wait_for_peers).
int fly(const formation::model::Scenario& scenario, const Options& opt) {
  for (int attempt = 1;; ++attempt) {
    UavAgent agent(scenario, opt, g_interrupted);
    const int rc = agent.run();
    formation::dds::exit_code_if_leaving_hangs(rc == UavAgent::kJoinAgain ? 1 : rc);
    if (rc != UavAgent::kJoinAgain) return rc;
    if (attempt == 6) {
      spdlog::error("DDS Security: not every peer matched in {} attempts", attempt);
      return 1;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One UAV of the formation: local solver + DDS exchange"};
  CommandLine cli;
  add_options(app, cli);
  Options& opt = cli.agent;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("uav " + std::to_string(opt.id), cli.log_level);
  const auto joined = formation::dds::resolve_participant_options(cli.participant, "uav" + std::to_string(opt.id), opt.scenario);
  if (!joined) return 2;
  opt.domain = joined->domain;
  opt.qos = joined->qos;
  opt.transport = joined->transport;
  // A rejoining agent talks UDPv4 only, as a resumed ground station does:
  // over shared memory the other participants' writers may go on writing
  // into the port the killed agent held, and the new agent hears nothing
  // (docs/faults.md, "Crash and rejoin").
  if (opt.rejoin) opt.transport = formation::dds::Transport::kUdp;
  opt.mission = joined->mission;
  opt.security = joined->security;
  opt.naming = joined->naming;
  formation::model::Scenario scenario;
  try {
    scenario = formation::model::load_scenario(opt.scenario);
    if (const auto refusal = formation::model::wire::check_wire(scenario))
      throw formation::model::ScenarioError(opt.scenario, refusal->field, refusal->what);
  } catch (const formation::model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (scenario.uav_index(opt.id) < 0) {
    spdlog::error("{}: uavs: no UAV with id {}", opt.scenario, opt.id);
    return 2;
  }
  if (cli.check_only) return 0;
  // As the ground station refuses it (exit 4): no participant here could
  // discover any other on this domain.
  if (const auto why = formation::dds::discovery_port_held(opt.domain)) {
    spdlog::error("{}", *why);
    return 4;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return fly(scenario, opt);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
