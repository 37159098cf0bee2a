// uav_agent --scenario FILE --id K [--lockstep | --realtime]
//
// One UAV of the formation as its own process (uav_agent.h).
// Exit codes: 0 done (or killed by command), 2 bad input, 1 failure.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>

#include "formation/dds/command_line.h"
#include "formation/dds/qos_file.h"
#include "formation/log/log.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "uav_agent.h"

namespace {
std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One UAV of the formation: local solver + DDS exchange"};
  formation::agent::Options opt;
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
      formation::agent::UavAgent agent(scenario, opt, g_interrupted);
      const int rc = agent.run();
      formation::dds::exit_code_if_leaving_hangs(rc == formation::agent::UavAgent::kJoinAgain ? 1 : rc);
      if (rc != formation::agent::UavAgent::kJoinAgain) return rc;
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
