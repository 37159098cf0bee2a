#pragma once
// The command-line vocabulary shared by the programs that join a mission.
//
// Numbers as people write them. CLI11 reads integers with
// base 0, so `--id 010` would be UAV 8 and `--id 0x1` UAV 1: an id must be
// decimal digits (010 is 10, as the scenario parser reads it).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "formation/dds/node.h"
#include "formation/dds/security.h"

namespace formation::dds {

inline CLI::Validator decimal_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "expected a decimal integer, got '" + text + "'";
        text.erase(0, std::min(text.find_first_not_of('0'), text.size() - 1));  // 010 -> 10
        return {};
      },
      "DECIMAL");
}

// --security DIR of every program that joins the mission's DDS domain
// (docs/security.md); $FORMATION_SECURITY when not given.
inline CLI::Option* add_security_option(CLI::App& app, std::string& keystore) {
  return app
      .add_option("--security", keystore,
                  "DDS Security keystore (deploy/keystore.sh): authenticate, encrypt, and publish and read only "
                  "what this participant's signed permissions allow (default: $FORMATION_SECURITY, else off)")
      ->envname("FORMATION_SECURITY");
}

// The options every program that joins the mission's domain takes (the
// agent and the ground station), as typed.
struct ParticipantOptions {
  int domain = 0;
  std::string qos, transport = "default", mission, keystore;
  bool ros2_names = false;
};

// --domain, --qos, --transport, --mission, --security and --ros2-names, with their
// environment defaults. `mission_help` says what this program does with a
// mission that is not its own.
void add_participant_options(CLI::App& app, ParticipantOptions& options, const std::string& mission_help);

// What those options resolve to.
struct Participation {
  int domain = 0;
  std::string qos;  // --qos, else default_qos_file()
  Transport transport = Transport::kDefault;
  MissionId mission = 0;
  std::optional<Credentials> security;
  Naming naming = Naming::kFormation;
};

// The QoS file (the installed default when --qos is not given), the mission
// id (given, else derived from the scenario file), the transport and
// `participant`'s credentials in the keystore. nullopt with the refusal
// logged, for the program to exit 2.
std::optional<Participation> resolve_participant_options(const ParticipantOptions& options,
                                                         const std::string& participant,
                                                         const std::string& scenario_path);

}  // namespace formation::dds
