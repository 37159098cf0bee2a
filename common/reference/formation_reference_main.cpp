// formation_reference --scenario FILE --out DIR [--policy formation|naive]
// The centralized reference run: writes DIR/trajectory.csv and DIR/results.json.
// Exit codes: 0 done, 2 bad command line or scenario (nothing written), 1 failure.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "reference_mission.h"

int main(int argc, char** argv) {
  CLI::App app{"Centralized receding-horizon reference for a formation scenario"};
  std::string scenario_path, out_dir, policy = "formation";
  int max_steps = -1;
  bool verbose = false;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--policy", policy, "formation (the paper's model) or naive (fly the slots)")
      ->check(CLI::IsMember({"formation", "naive"}));
  app.add_option("--steps", max_steps, "stop after this many control steps (default: whole mission)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--verbose", verbose, "one solver line per step on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  using namespace formation;
  model::Scenario scenario;
  try {
    std::vector<std::string> warnings;
    scenario = model::load_scenario(scenario_path, &warnings);
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  } catch (const model::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(out_dir);
    reference::MissionOptions options;
    options.policy = policy == "naive" ? model::Policy::kNaive : model::Policy::kFormation;
    options.max_steps = max_steps;
    options.verbose = verbose;
    const reference::MissionLog log = reference::run_reference_mission(scenario, options);
    const model::MissionResults results =
        model::compute_results(scenario, log.trajectory, log.solver, log.wall_s, policy);
    const std::filesystem::path out(out_dir);
    model::write_trajectory_csv((out / "trajectory.csv").string(), log.trajectory);
    model::write_text_atomically((out / "results.json").string(), results.to_json().dump(2) + "\n");
    std::printf("%s (%s): %d steps in %.2f s wall; P_r %.3f, P_m %.3f, energy %.4g J, "
                "min separation %.1f m, terrain clearance %.1f m, connected %.3f\n",
                scenario.name.c_str(), policy.c_str(), results.steps, results.wall_s,
                results.p_r.overall, results.p_m.overall, results.energy_j, results.min_separation_m,
                results.terrain_clearance_min_m, results.connected_fraction);
    std::printf("results: %s\n", (out / "results.json").string().c_str());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
