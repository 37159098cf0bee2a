// uav_agent --scenario FILE --id K [--lockstep | --realtime]
// uav_agent --scenario FILE --ids 1-12 [...]
//
// One UAV of the formation as its own process (uav_agent.h), or, for
// simulation, several UAVs' agents in one process on one DDS participant,
// each with its own planner, clock and writers on its own thread (as ROS 2
// runs several nodes in one component container).
// Exit codes: 0 done (or killed by command), 2 bad input, 1 failure; of a
// process with several agents, the first agent's (in id order) that was not 0.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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
  std::string ids;  // --ids: several agents in this process
};

// "1-12", "1,3,5-8": the ids in increasing order, each once; nullopt with
// `error` set for anything else.
std::optional<std::vector<int>> parse_ids(const std::string& text, std::string& error) {
  std::set<int> ids;
  std::stringstream in(text);
  std::string item;
  auto number = [&](const std::string& t, int& out) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    out = std::stoi(t);
    return true;
  };
  while (std::getline(in, item, ',')) {
    const auto dash = item.find('-');
    int first = 0, last = 0;
    const bool ok = dash == std::string::npos ? number(item, first) && number(item, last)
                                              : number(item.substr(0, dash), first) && number(item.substr(dash + 1), last);
    if (!ok || first > last) {
      error = "--ids " + text + ": '" + item + "' is not an id or a range a-b (a <= b) of ids";
      return std::nullopt;
    }
    if (last - first >= 10000) {
      error = "--ids " + text + ": the range '" + item + "' is longer than 10000 ids";
      return std::nullopt;
    }
    for (int id = first; id <= last; ++id) ids.insert(id);
  }
  if (ids.empty()) {
    error = "--ids " + text + ": no id given";
    return std::nullopt;
  }
  return std::vector<int>(ids.begin(), ids.end());
}

void add_options(CLI::App& app, CommandLine& cli) {
  Options& opt = cli.agent;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  auto* one = app.add_option("--id", opt.id, "this UAV's id in the scenario")->transform(formation::dds::decimal_integer());
  app.add_option("--ids", cli.ids,
                 "simulation: the agents of these UAVs in this one process, on one DDS participant (e.g. 1-12 or "
                 "1,3,5-8); a signal to the process reaches all of them")
      ->excludes(one);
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

// Several agents on one participant, each on its own thread. The node is
// deleted before the agents: its DDS threads call into their mailboxes.
int host(const formation::model::Scenario& scenario, const Options& base, const std::vector<int>& ids,
         const std::string& name) {
  std::vector<std::unique_ptr<UavAgent>> agents;
  auto node = std::make_unique<formation::dds::Node>(name, base.qos, base.domain, base.mission, base.transport,
                                                     std::nullopt, base.naming);
  // One state and one round reader per UAV for the whole process, not per
  // agent: endpoints and the samples taken fall by the agents it hosts.
  formation::agent::SharedInbox inbox(*node, scenario, ids);
  for (size_t i = 0; i < ids.size(); ++i) {
    Options o = base;
    o.id = ids[i];
    o.reports_node_counters = i == 0;
    agents.push_back(std::make_unique<UavAgent>(scenario, o, g_interrupted, *node, inbox));
  }
  inbox.open();
  std::vector<int> codes(ids.size(), 0);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < ids.size(); ++i)
    threads.emplace_back([&, i] {
      formation::log::set_thread_name("uav " + std::to_string(ids[i]));
      try {
        codes[i] = agents[i]->run();
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        codes[i] = 1;
      }
    });
  for (auto& t : threads) t.join();
  int rc = 0;
  for (int c : codes)
    if (c != 0) {
      rc = c;
      break;
    }
  formation::dds::exit_code_if_leaving_hangs(rc);
  node.reset();
  return rc;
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
  std::vector<int> ids{opt.id};
  if (!cli.ids.empty()) {
    std::string error;
    const auto parsed = parse_ids(cli.ids, error);
    formation::log::init("uavs " + cli.ids, cli.log_level);
    if (!parsed) {
      spdlog::error("{}", error);
      return 2;
    }
    ids = *parsed;
  } else if (app.count("--id") == 0) {
    formation::log::init("uav_agent", cli.log_level);
    spdlog::error("give --id K (one agent) or --ids LIST (several in this process)");
    return 2;
  } else {
    formation::log::init("uav " + std::to_string(opt.id), cli.log_level);
  }
  if (ids.size() > 1 && !cli.participant.keystore.empty()) {
    // A participant's identity is one UAV's: its permissions let it write
    // only that UAV's topics (docs/security.md).
    spdlog::error("--ids with --security: under DDS Security every agent needs its own participant (its identity "
                  "is one UAV's); run one agent per process (--id)");
    return 2;
  }
  const std::string participant = cli.ids.empty() ? "uav" + std::to_string(opt.id) : "uavs" + cli.ids;
  const auto joined = formation::dds::resolve_participant_options(cli.participant, participant, opt.scenario);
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
  for (int id : ids)
    if (scenario.uav_index(id) < 0) {
      spdlog::error("{}: uavs: no UAV with id {}", opt.scenario, id);
      return 2;
    }
  if (ids.size() > 1 && opt.rejoin) {
    spdlog::error("--ids with --rejoin: a restarted agent rejoins in a process of its own (--id)");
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
    if (ids.size() > 1) return host(scenario, opt, ids, participant);
    opt.id = ids.front();
    return fly(scenario, opt);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
