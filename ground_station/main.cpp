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

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "formation/dds/command_line.h"
#include "formation/dds/domain_ports.h"
#include "formation/log/log.h"
#include "formation/model/flight_record.h"
#include "formation/model/output_dir.h"
#include "formation/model/scenario_file.h"
#include "formation/model/wire_bounds.h"
#include "start_gate.h"
#include "station.h"

namespace {

namespace model = formation::model;
using formation::ground_station::Options;

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

// The command line as typed.
struct CommandLine {
  Options station;
  formation::dds::ParticipantOptions participant;
  bool lockstep = false, check_only = false;
  std::string log_level = "info";
};

void add_options(CLI::App& app, CommandLine& cli) {
  Options& opt = cli.station;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--out", opt.out, "output directory")->required();
  auto* ls = app.add_flag("--lockstep", cli.lockstep, "drive simulated time (default)");
  auto* rt = app.add_flag("--realtime", opt.realtime, "agents run on the wall clock; only observe")->excludes(ls);
  app.add_flag("--resume", opt.resume,
               "real time: take back the running mission whose station stopped (a crash, a SIGKILL): OUTDIR's "
               "station.json, trajectory.csv and events.csv are kept and continued, the agents send again the "
               "reports it missed (docs/faults.md)")
      ->needs(rt);
  formation::dds::add_participant_options(app, cli.participant,
                               "samples of another mission are refused, and a domain another mission uses is refused");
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
  app.add_flag("--check", cli.check_only, "only check the scenario and the options, start nothing");
  app.add_option("--commands", opt.commands,
                 "operator commands, one per line: '-' stdin (default), a file, or '' for none");
  app.add_flag("!--no-dashboard", opt.dashboard, "serve no dashboard");
  app.add_option("--dashboard-host", opt.dashboard_options.host,
                 "address the dashboard listens on (default 127.0.0.1)");
  app.add_option("--dashboard-port", opt.dashboard_options.port, "its port (default 0: any free one, printed at start)")
      ->transform(formation::dds::decimal_integer())
      ->check(CLI::Range(0, 65535));
  app.add_option("--dashboard-token", opt.dashboard_options.token,
                 "the secret every dashboard request must carry (default: $FORMATION_DASHBOARD_TOKEN, else a "
                 "random one per run, printed in the page's address in the log)")
      ->envname("FORMATION_DASHBOARD_TOKEN");
  app.add_option("--foxglove-port", opt.foxglove_options.port,
                 "serve the Foxglove WebSocket protocol on this port of the dashboard's host, with its secret "
                 "(ws://HOST:PORT/?token=T; 0: any free port, printed at start; default: off)")
      ->check(CLI::Range(0, 65535))
      ->each([&opt](const std::string&) { opt.foxglove = true; });
  app.add_option("--foxglove-allow-origin", opt.foxglove_options.allowed_origins,
                 "a browser origin allowed to connect to the Foxglove bridge, e.g. https://app.foxglove.dev "
                 "(repeatable; default: none, only clients that send no Origin)");
  app.add_flag("--dashboard-open", opt.dashboard_options.open,
               "serve the dashboard without a secret (loopback addresses only): any program on this machine "
               "can then command the mission");
  formation::log::add_log_level_option(app, cli.log_level);
  formation::log::add_version_flag(app);
}

// --check: one summary line, then the UAV ids as the parser read them (the
// launcher takes them from here rather than from the YAML text).
void print_check(const model::Scenario& scenario) {
  std::printf("%s: %zu UAVs, %g s, %zu threats, %zu faults\n", scenario.name.c_str(), scenario.uavs.size(),
              scenario.time.duration, scenario.threats.size(), scenario.faults.size());
  std::printf("uav_ids:");
  for (const auto& uav : scenario.uavs) std::printf(" %d", uav.id);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground station: threats, operator commands, lockstep clock, connectivity and trajectory logs"};
  CommandLine cli;
  add_options(app, cli);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("ground_station", cli.log_level);
  Options& opt = cli.station;
  const auto joined = formation::dds::resolve_participant_options(cli.participant, "ground_station", opt.scenario);
  if (!joined) return 2;
  opt.domain = joined->domain;
  opt.qos = joined->qos;
  opt.transport = joined->transport;
  // A resumed station talks UDPv4 only (loopback on one host). Over shared
  // memory, the agents' writers kept the killed station's port open and
  // went on writing into it: in 2 of 7 resumed runs on one host the new
  // station's readers heard nothing of some UAVs, and in none of 6 over
  // UDP (docs/faults.md, "A ground station taken back").
  if (opt.resume) opt.transport = formation::dds::Transport::kUdp;
  opt.mission = joined->mission;
  opt.security = joined->security;
  opt.naming = joined->naming;
  // The Foxglove bridge takes the dashboard's host and secret: the same
  // checks, also when the page itself is not served.
  if (opt.dashboard || opt.foxglove)
    if (const auto refusal = formation::ground_station::check_dashboard_options(opt.dashboard_options)) {
      spdlog::error("{}", *refusal);
      return 2;
    }
  model::Scenario scenario;
  try {
    scenario = model::load_scenario(opt.scenario);
    opt.scenario_text = model::read_text_file(opt.scenario);
    // What the DDS types cannot carry is refused here, before anything flies.
    if (const auto refusal = model::wire::check_wire(scenario))
      throw model::ScenarioError(opt.scenario, refusal->field, refusal->what);
  } catch (const std::runtime_error& e) {  // ScenarioError included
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
  try {
    model::check_output_dir(opt.out);
  } catch (const std::exception& e) {
    spdlog::error("--out {}", e.what());
    return 2;
  }
  if (cli.check_only) {
    print_check(scenario);
    return 0;
  }
  // A domain this host cannot discover on is refused before anything is
  // touched, as one another mission holds: the launcher tries another.
  if (const auto why = formation::dds::discovery_port_held(opt.domain)) {
    spdlog::error("{}", *why);
    return formation::ground_station::kExitDomainInUse;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    // A previous run's outputs are moved aside first: trajectory.csv and
    // events.csv are written as the mission flies (journal.h). A resumed
    // station continues them.
    if (!opt.resume) model::prepare_output_dir(opt.out);
    formation::ground_station::GroundStation station(scenario, opt, g_interrupted);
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
