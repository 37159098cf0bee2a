#include "formation/dds/command_line.h"

#include <spdlog/spdlog.h>

#include "formation/dds/qos_file.h"

namespace formation::dds {

void add_participant_options(CLI::App& app, ParticipantOptions& options, const std::string& mission_help) {
  app.add_option("--domain", options.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)")
      ->envname("ROS_DOMAIN_ID")
      ->transform(decimal_integer())
      ->check(CLI::Range(0, 232));
  app.add_option("--qos", options.qos,
                 "QoS profiles XML (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else the installed "
                 "share/uav_formation/dds/formation_qos.xml)")
      ->check(CLI::ExistingFile);
  app.add_option("--transport", options.transport,
                 "default (shared memory on one host, UDP across) or udp (UDPv4 only, no data sharing: "
                 "as between machines)")
      ->check(CLI::IsMember({"default", "udp"}));
  app.add_option("--mission", options.mission,
                 "the mission's identity, 1-16 hex digits (default: derived from the scenario file's bytes); " +
                     mission_help);
  add_security_option(app, options.keystore);
}

std::optional<Participation> resolve_participant_options(const ParticipantOptions& options,
                                                         const std::string& participant,
                                                         const std::string& scenario_path) {
  Participation p;
  p.domain = options.domain;
  if (!load_security_option(options.keystore, participant, p.security)) return std::nullopt;
  p.qos = options.qos;
  if (p.qos.empty()) {
    try {
      p.qos = default_qos_file();
    } catch (const std::runtime_error& e) {
      spdlog::error("{}", e.what());
      return std::nullopt;
    }
  }
  if (const auto id = mission_option(options.mission, scenario_path)) {
    p.mission = *id;
  } else {
    spdlog::error("--mission {}: expected 1 to 16 hex digits", options.mission);
    return std::nullopt;
  }
  try {
    check_qos_profiles(p.qos);
  } catch (const std::runtime_error& e) {
    spdlog::error("--qos {}", e.what());
    return std::nullopt;
  }
  if (options.transport == "udp") p.transport = Transport::kUdp;
  return p;
}

}  // namespace formation::dds
