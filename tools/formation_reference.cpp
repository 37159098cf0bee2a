// formation_reference --scenario FILE --out DIR [--policy formation|naive|distributed]
// The centralized reference run (formation, naive), or the in-process swarm
// of local planners (distributed: the agents' method without processes or
// DDS, common/sim/swarm.h): writes DIR/trajectory.csv,
// DIR/connectivity.csv, DIR/results.json, DIR/events.csv (faults and
// reconfigurations; both apply the scenario's faults), DIR/links.csv for the
// swarm, and DIR/report.html with what formation_report needs to draw it
// again (scenario.yaml, threats.json, solver.csv).
// Exit codes: 0 done, 2 bad command line or scenario (nothing written), 1 failure.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <algorithm>

#include "formation/log/log.h"
#include "formation/log/progress.h"
#include "formation/model/flight_record.h"
#include "formation/model/metrics.h"
#include "formation/model/output_dir.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_overrides.h"
#include "formation/sim/swarm.h"
#include "formation/report/report.h"
#include "reference_mission.h"

int main(int argc, char** argv) {
  CLI::App app{"Centralized receding-horizon reference for a formation scenario"};
  std::string scenario_path, out_dir, policy = "formation";
  int max_steps = -1, rounds = 3;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool verbose = false;
  double price_weight = 0.5;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--policy", policy,
                 "formation (the paper's model, solved jointly), naive (fly the slots), distributed "
                 "(the agents' local planners, in process), or the joint solve's ablations no-links (no backbone "
                 "link rows) and no-jamming (jammers fly their slots, no radar jammed or missile site shielded "
                 "in the plan)")
      ->check(CLI::IsMember({"formation", "naive", "distributed", "no-links", "no-jamming"}));
  app.add_option("--rounds", rounds, "distributed: exchange rounds per control step")->check(CLI::Range(1, 50));
  app.add_option("--threads", threads, "distributed: threads the planners of a round run on (default: one per core)")
      ->check(CLI::Range(1, 256));
  app.add_option("--price-weight", price_weight,
                 "distributed: β, the weight of the neighbours' prices in the local costs (0 = split update only)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--steps", max_steps, "stop after this many control steps (default: whole mission)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--verbose", verbose, "one solver line per step on stderr");
  std::vector<std::string> overrides;
  app.add_option("--set", overrides,
                 "section.key=value: changes one scalar of the scenario before it is checked (repeatable; the "
                 "changed scenario is the run's scenario.yaml), e.g. --set weights.energy=2e-5");
  std::vector<double> role_weights;
  app.add_option("--role-weights", role_weights,
                 "R,J,M: the shares of the weighted sum held by the reconnaissance UAVs, the radar jammers and "
                 "the missile jammers (each split equally among its role's UAVs)")
      ->expected(3)
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  bool reconfigure = true;
  app.add_flag("!--no-reconfigure", reconfigure,
               "ablation: a killed UAV's slot and targets are not reassigned (docs/faults.md)");
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  formation::log::init("formation_reference", verbose && log_level == "info" ? "debug" : log_level);

  using namespace formation;
  model::Scenario scenario;
  std::string scenario_text;  // kept in the output directory (formation_report)
  try {
    std::vector<std::string> warnings;
    scenario_text = model::read_text_file(scenario_path);
    if (!overrides.empty() || !role_weights.empty()) {
      std::vector<model::KeyOverride> keys;
      for (const auto& o : overrides) keys.push_back(model::parse_key_override(o, "--set"));
      std::optional<model::RoleWeights> roles;
      if (!role_weights.empty()) roles = model::RoleWeights{role_weights[0], role_weights[1], role_weights[2]};
      scenario_text = model::apply_overrides(scenario_text, scenario_path, keys, roles);
    }
    scenario = model::parse_scenario(scenario_text, scenario_path, &warnings);
    for (const auto& w : warnings) spdlog::warn("{}", w);
  } catch (const model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  try {
    model::prepare_output_dir(out_dir);
  } catch (const std::exception& e) {
    spdlog::error("--out {}", e.what());
    return 2;
  }
  try {
    const std::filesystem::path out(out_dir);
    model::MissionResults results;
    nlohmann::json extra;
    const int n_uavs = static_cast<int>(scenario.uavs.size());
    log::Progress progress(max_steps >= 0 ? std::min(max_steps, scenario.time.steps()) : scenario.time.steps(),
                           scenario.time.dt);
    spdlog::info("{}: {} UAVs, {} steps, policy {}", scenario.name, n_uavs, scenario.time.steps(), policy);
    if (policy == "distributed") {
      sim::SwarmOptions options;
      options.rounds = rounds;
      options.threads = threads;
      options.max_steps = max_steps;
      options.price_weight = price_weight;
      options.verbose = verbose;
      options.reconfigure = reconfigure;
      options.progress = [&](int done, int alive) { progress.update(done, alive, n_uavs); };
      const sim::SwarmLog log = sim::run_swarm_mission(scenario, options);
      planning::write_events_csv((out / "events.csv").string(), log.events);
      results = model::compute_results(scenario, log.trajectory, log.solver, log.wall_s, policy);
      std::vector<double> per_step = log.step_solve_ms;
      std::sort(per_step.begin(), per_step.end());
      const auto quantile = [&](double q) {
        return per_step.empty() ? 0.0 : per_step[static_cast<size_t>(q * (per_step.size() - 1))];
      };
      double total = 0;
      for (double v : per_step) total += v;
      extra = {{"rounds", rounds},
               {"price_weight", price_weight},
               {"link_fallbacks", log.link_fallbacks},
               {"link_shortfalls", log.link_shortfalls},
               {"max_link_shortfall_m", log.max_link_shortfall_m},
               {"elastic_fallbacks", log.elastic_fallbacks},
               {"split_shortfalls", log.split_shortfalls},
               {"max_split_shortfall_m", log.max_split_shortfall_m},
               {"holds", log.holds},
               {"stale_inputs", log.stale},
               {"refused_inputs", log.refused},
               {"one_sided_couplings", log.one_sided},
               {"round_sample_deliveries", log.deliveries},
               {"broadcast_round_sample_deliveries", log.broadcast_deliveries},
               {"guarded_pairs", log.guarded},
               {"reconfigurations", log.reconfigurations},
               {"heard_on_another_epoch", log.other_epoch},
               {"local_solves", log.rounds_solved},
               {"solve_ms_per_agent_step",
                {{"mean", per_step.empty() ? 0.0 : total / per_step.size()},
                 {"median", quantile(0.5)},
                 {"p99", quantile(0.99)}}}};
      model::write_trajectory_csv((out / "trajectory.csv").string(), log.trajectory);
      std::ostringstream links;
      links << "t,id,neighbour,distance\n";
      for (const auto& l : log.links) links << l.t << "," << l.id << "," << l.neighbour << "," << l.distance << "\n";
      model::write_text_atomically((out / "links.csv").string(), links.str());
    } else {
      reference::MissionOptions options;
      options.policy = policy == "naive"        ? model::Policy::kNaive
                       : policy == "no-links"   ? model::Policy::kNoLinks
                       : policy == "no-jamming" ? model::Policy::kNoJamming
                                                : model::Policy::kFormation;
      options.max_steps = max_steps;
      options.verbose = verbose;
      options.reconfigure = reconfigure;
      options.progress = [&](int done, int alive) { progress.update(done, alive, n_uavs); };
      const reference::MissionLog log = reference::run_reference_mission(scenario, options);
      planning::write_events_csv((out / "events.csv").string(), log.events);
      results = model::compute_results(scenario, log.trajectory, log.solver, log.wall_s, policy);
      model::write_trajectory_csv((out / "trajectory.csv").string(), log.trajectory);
    }
    nlohmann::json json = results.to_json();
    if (!extra.is_null()) json["swarm"] = extra;
    model::write_text_atomically((out / "results.json").string(), json.dump(2) + "\n");
    // What formation_report needs besides the above, then the report itself.
    model::write_scenario_copy(out_dir, scenario_text);
    model::write_threat_timeline((out / "threats.json").string(), model::ScenarioTimeline(scenario));
    model::write_solver_csv((out / "solver.csv").string(), results.solver.solve_ms);
    model::write_connectivity_csv((out / "connectivity.csv").string(),
                                  model::connectivity_series(scenario, model::read_trajectory_csv((out / "trajectory.csv").string())));
    const std::string report = report::write_report(out_dir);
    std::printf("%s (%s): %d steps in %.2f s wall; P_r %.3f, P_m %.3f, energy %.4g J, "
                "min separation %.1f m, terrain clearance %.1f m, connected %.3f\n",
                scenario.name.c_str(), policy.c_str(), results.steps, results.wall_s,
                results.p_r.overall, results.p_m.overall, results.energy_j, results.min_separation_m,
                results.terrain_clearance_min_m, results.connected_fraction);
    std::printf("%s\n", results.safety.summary().c_str());
    std::printf("results: %s\nreport: %s\n", (out / "results.json").string().c_str(), report.c_str());
    return results.safety.ok ? 0 : model::kExitSafetyViolated;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
