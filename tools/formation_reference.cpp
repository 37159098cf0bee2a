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

namespace {

using namespace formation;

// What the command line asks for.
struct Options {
  std::string scenario_path, out_dir, policy = "formation";
  int max_steps = -1, rounds = 3;
  bool until_settled = false;  // --max-rounds: rounds stop on a residual, at most `rounds`
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool verbose = false, reconfigure = true;
  double price_weight = 0.5;
  std::vector<std::string> overrides;
  std::vector<double> role_weights;
  std::string log_level = "info";
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario_path, "scenario YAML file")->required();
  app.add_option("--out", o.out_dir, "output directory")->required();
  app.add_option("--policy", o.policy,
                 "formation (the paper's model, solved jointly), naive (fly the slots), distributed "
                 "(the agents' local planners, in process), or the joint solve's ablations no-links (no backbone "
                 "link rows) and no-jamming (jammers fly their slots, no radar jammed or missile site shielded "
                 "in the plan)")
      ->check(CLI::IsMember({"formation", "naive", "distributed", "no-links", "no-jamming"}));
  auto* fixed = app.add_option("--rounds", o.rounds, "distributed: exactly this many exchange rounds per control step")
                    ->check(CLI::Range(1, planning::kMaxRounds));
  app.add_option_function<int>(
         "--max-rounds",
         [&o](int m) {
           o.rounds = m;
           o.until_settled = true;
         },
         "distributed: exchange rounds until each UAV and its neighbours settled, at most this many")
      ->check(CLI::Range(1, planning::kMaxRounds))
      ->excludes(fixed);
  app.add_option("--threads", o.threads, "distributed: threads the planners of a round run on (default: one per core)")
      ->check(CLI::Range(1, 256));
  app.add_option("--price-weight", o.price_weight,
                 "distributed: β, the weight of the neighbours' prices in the local costs (0 = split update only)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--steps", o.max_steps, "stop after this many control steps (default: whole mission)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--verbose", o.verbose, "one solver line per step on stderr");
  app.add_option("--set", o.overrides,
                 "section.key=value: changes one scalar of the scenario before it is checked (repeatable; the "
                 "changed scenario is the run's scenario.yaml), e.g. --set weights.energy=2e-5");
  app.add_option("--role-weights", o.role_weights,
                 "R,J,M: the shares of the weighted sum held by the reconnaissance UAVs, the radar jammers and "
                 "the missile jammers (each split equally among its role's UAVs)")
      ->expected(3)
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("!--no-reconfigure", o.reconfigure,
               "ablation: a killed UAV's slot and targets are not reassigned (docs/faults.md)");
  log::add_log_level_option(app, o.log_level);
  log::add_version_flag(app);
}

// The scenario as the run flies it, and its text (kept in the output
// directory for formation_report): the file with --set and --role-weights
// applied. Throws ScenarioError / runtime_error naming what is wrong.
std::pair<model::Scenario, std::string> load_scenario(const Options& o) {
  std::string text = model::read_text_file(o.scenario_path);
  if (!o.overrides.empty() || !o.role_weights.empty()) {
    std::vector<model::KeyOverride> keys;
    for (const auto& key : o.overrides) keys.push_back(model::parse_key_override(key, "--set"));
    std::optional<model::RoleWeights> roles;
    if (!o.role_weights.empty()) roles = model::RoleWeights{o.role_weights[0], o.role_weights[1], o.role_weights[2]};
    text = model::apply_overrides(text, o.scenario_path, keys, roles);
  }
  std::vector<std::string> warnings;
  model::Scenario scenario = model::parse_scenario(text, o.scenario_path, &warnings);
  for (const auto& w : warnings) spdlog::warn("{}", w);
  return {std::move(scenario), std::move(text)};
}

// results.json's "swarm" block: the coordination figures of the in-process run.
nlohmann::json swarm_figures(const Options& o, const sim::SwarmLog& log) {
  std::vector<double> per_step = log.step_solve_ms;
  std::sort(per_step.begin(), per_step.end());
  const auto quantile = [&](double q) {
    return per_step.empty() ? 0.0 : per_step[static_cast<size_t>(q * (per_step.size() - 1))];
  };
  double total = 0;
  for (double v : per_step) total += v;
  nlohmann::json figures = planning::to_json(log.planning);
  figures["rounds"] = o.rounds;
  figures["rounds_until_settled"] = o.until_settled;
  figures["price_weight"] = o.price_weight;
  figures["round_sample_deliveries"] = log.deliveries;
  figures["broadcast_round_sample_deliveries"] = log.broadcast_deliveries;
  figures["reconfigurations"] = log.reconfigurations;
  figures["heard_on_another_epoch"] = log.other_epoch;
  figures["solve_ms_per_agent_step"] = {{"mean", per_step.empty() ? 0.0 : total / per_step.size()},
                                        {"median", quantile(0.5)},
                                        {"p99", quantile(0.99)}};
  return figures;
}

// The in-process swarm: writes events.csv, trajectory.csv and links.csv.
nlohmann::json fly_swarm(const Options& o, const model::Scenario& scenario, log::Progress& progress,
                         model::MissionResults& results) {
  const std::filesystem::path out(o.out_dir);
  const int n_uavs = static_cast<int>(scenario.uavs.size());
  sim::SwarmOptions options;
  options.rounds = o.rounds;
  options.until_settled = o.until_settled;
  options.threads = o.threads;
  options.max_steps = o.max_steps;
  options.price_weight = o.price_weight;
  options.verbose = o.verbose;
  options.reconfigure = o.reconfigure;
  options.progress = [&](int done, int alive) { progress.update(done, alive, n_uavs); };
  const sim::SwarmLog log = sim::run_swarm_mission(scenario, options);
  mission::write_events_csv((out / "events.csv").string(), log.events);
  results = model::compute_results(scenario, log.trajectory, log.solver, log.wall_s, o.policy);
  model::write_trajectory_csv((out / "trajectory.csv").string(), log.trajectory);
  std::ostringstream links;
  links << "t,id,neighbour,distance\n";
  for (const auto& l : log.links) links << l.t << "," << l.id << "," << l.neighbour << "," << l.distance << "\n";
  model::write_text_atomically((out / "links.csv").string(), links.str());
  return swarm_figures(o, log);
}

// The centralized reference (or the naive baseline, or an ablation): writes
// events.csv and trajectory.csv; returns results.json's "reference" block.
nlohmann::json fly_reference(const Options& o, const model::Scenario& scenario, log::Progress& progress,
                             model::MissionResults& results) {
  const std::filesystem::path out(o.out_dir);
  const int n_uavs = static_cast<int>(scenario.uavs.size());
  reference::MissionOptions options;
  options.policy = o.policy == "naive"        ? model::Policy::kNaive
                   : o.policy == "no-links"   ? model::Policy::kNoLinks
                   : o.policy == "no-jamming" ? model::Policy::kNoJamming
                                              : model::Policy::kFormation;
  options.max_steps = o.max_steps;
  options.verbose = o.verbose;
  options.reconfigure = o.reconfigure;
  options.progress = [&](int done, int alive) { progress.update(done, alive, n_uavs); };
  const reference::MissionLog log = reference::run_reference_mission(scenario, options);
  mission::write_events_csv((out / "events.csv").string(), log.events);
  results = model::compute_results(scenario, log.trajectory, log.solver, log.wall_s, o.policy);
  model::write_trajectory_csv((out / "trajectory.csv").string(), log.trajectory);
  // Steps flown on the link fallback's plan (docs/model.md, "The joint reference").
  return {{"link_fallbacks", log.link_fallbacks}};
}

// Flies the mission, writes every output file and the report; returns the exit code.
int fly(const Options& o, const model::Scenario& scenario, const std::string& scenario_text) {
  const std::filesystem::path out(o.out_dir);
  log::Progress progress(o.max_steps >= 0 ? std::min(o.max_steps, scenario.time.steps()) : scenario.time.steps(),
                         scenario.time.dt);
  spdlog::info("{}: {} UAVs, {} steps, policy {}", scenario.name, scenario.uavs.size(), scenario.time.steps(),
               o.policy);
  model::MissionResults results;
  nlohmann::json json;
  if (o.policy == "distributed") {
    const nlohmann::json swarm = fly_swarm(o, scenario, progress, results);
    json = results.to_json();
    json["swarm"] = swarm;
  } else {
    const nlohmann::json reference = fly_reference(o, scenario, progress, results);
    json = results.to_json();
    json["reference"] = reference;
  }
  model::write_text_atomically((out / "results.json").string(), json.dump(2) + "\n");
  // What formation_report needs besides the above, then the report itself.
  model::write_scenario_copy(o.out_dir, scenario_text);
  model::write_threat_timeline((out / "threats.json").string(), model::ScenarioTimeline(scenario));
  model::write_solver_csv((out / "solver.csv").string(), results.solver.solve_ms);
  model::write_connectivity_csv(
      (out / "connectivity.csv").string(),
      model::connectivity_series(scenario, model::read_trajectory_csv((out / "trajectory.csv").string())));
  const std::string report = report::write_report(o.out_dir);
  std::printf("%s (%s): %d steps in %.2f s wall; P_r %.3f, P_m %.3f, energy %.4g J, "
              "min separation %.1f m, terrain clearance %.1f m, connected %.3f\n",
              scenario.name.c_str(), o.policy.c_str(), results.steps, results.wall_s, results.p_r.overall,
              results.p_m.overall, results.energy_j, results.min_separation_m, results.terrain_clearance_min_m,
              results.connected_fraction);
  std::printf("%s\n", results.safety.summary().c_str());
  std::printf("results: %s\nreport: %s\n", (out / "results.json").string().c_str(), report.c_str());
  return results.safety.ok ? 0 : model::kExitSafetyViolated;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Centralized receding-horizon reference for a formation scenario"};
  Options options;
  add_options(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  log::init("formation_reference", options.verbose && options.log_level == "info" ? "debug" : options.log_level);

  model::Scenario scenario;
  std::string scenario_text;
  try {
    std::tie(scenario, scenario_text) = load_scenario(options);
  } catch (const std::runtime_error& e) {  // ScenarioError included
    spdlog::error("{}", e.what());
    return 2;
  }
  try {
    model::prepare_output_dir(options.out_dir);
  } catch (const std::exception& e) {
    spdlog::error("--out {}", e.what());
    return 2;
  }
  try {
    return fly(options, scenario, scenario_text);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
