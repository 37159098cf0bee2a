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
  app.add_flag("--ros2-names", options.ros2_names,
               "ROS 2 names on the wire: topics rt/<name>, types formation_msgs::msg::dds_::<Type>_, so ROS 2 "
               "tools see the mission (every process of a mission must agree; docs/ros2.md; default: "
               "$FORMATION_ROS2_NAMES, else off)")
      ->envname("FORMATION_ROS2_NAMES");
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
  if (options.ros2_names) p.naming = Naming::kRos2;
  return p;
}

}  // namespace formation::dds
