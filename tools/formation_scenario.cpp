// formation_scenario --uavs N --out FILE [--duration S] [--spacing M]
//
// Writes a scenario of N UAVs on the paper's threat field (see
// formation/model/scenario_generator.h), checked by loading it back.
// Exit codes: 0 written, 2 bad input, 1 cannot write.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <iostream>

#include "formation/log/log.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"

int main(int argc, char** argv) {
  CLI::App app{"Generate an N-UAV scenario on the paper's threat field"};
  formation::model::GeneratorOptions o;
  std::string out;
  app.add_option("--uavs", o.uavs, "number of UAVs")->required();
  app.add_option("--out", out, "scenario file to write")->required();
  app.add_option("--duration", o.duration, "mission length [s]");
  app.add_option("--spacing", o.spacing, "lattice pitch [m]");
  app.add_option("--comm-range", o.comm_range, "R_comm [m]");
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("formation_scenario", log_level);
  std::string text;
  try {
    text = formation::model::generate_scenario_yaml(o);
    formation::model::parse_scenario(text, out);  // what is written must load
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const formation::model::ScenarioError& e) {
    spdlog::error("generated scenario does not load: {}", e.what());
    return 2;
  }
  try {
    formation::model::write_text_atomically(out, text);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  std::cout << out << ": " << o.uavs << " UAVs, " << o.duration << " s\n";
  return 0;
}
