#pragma once
// Command-line numbers as people write them. CLI11 reads integers with
// base 0, so `--id 010` would be UAV 8 and `--id 0x1` UAV 1: an id must be
// decimal digits (010 is 10, as the scenario parser reads it).

#include <CLI/CLI.hpp>
#include <string>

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

}  // namespace formation::dds
