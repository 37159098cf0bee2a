// formation_rounds --scenario FILE --steps 10,40,80 [--rounds 20 | --max-rounds 10]
//                  [--closed-loop-rounds 3 | --closed-loop-max-rounds 10] [--out FILE.csv]
// The coordination itself, open loop (docs/results.md, "The rounds, open
// loop"): fly the in-process swarm to each step, then run that step's rounds
// there from the same states (R fixed, or until the residual stop), and
// after each round compare the joint plan the local planners reached with
// the joint solve of the same snapshot: objective gap, the largest
// violation of the true pair rows (collision, backbone link), and how many
// UAVs planned the round. Exit codes: 0 done, 2 bad input.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "formation/log/log.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/sim/round_study.h"

int main(int argc, char** argv) {
  CLI::App app{"Open-loop study of the exchange rounds against the joint solve"};
  std::string scenario_path, out_path;
  std::vector<int> steps;
  int rounds = 20, closed_loop_rounds = 3;
  double price_weight = 0.5;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--steps", steps, "control steps to study (comma separated)")
      ->required()->delimiter(',')->check(CLI::NonNegativeNumber);
  bool until_settled = false, flight_settles = false;
  auto* fixed = app.add_option("--rounds", rounds, "exactly this many rounds at each studied step")
                    ->check(CLI::Range(1, 100));
  app.add_option_function<int>(
         "--max-rounds",
         [&](int m) {
           rounds = m;
           until_settled = true;
         },
         "rounds that stop on a residual at each studied step, at most this many (the study ends at the round "
         "after which no UAV plans)")
      ->check(CLI::Range(1, formation::planning::kMaxRounds))
      ->excludes(fixed);
  auto* flight = app.add_option("--closed-loop-rounds", closed_loop_rounds,
                                "exactly this many rounds per step while flying to it")
                     ->check(CLI::Range(1, 50));
  app.add_option_function<int>(
         "--closed-loop-max-rounds",
         [&](int m) {
           closed_loop_rounds = m;
           flight_settles = true;
         },
         "rounds that stop on a residual, at most this many, while flying to the studied steps")
      ->check(CLI::Range(1, formation::planning::kMaxRounds))
      ->excludes(flight);
  app.add_option("--out", out_path,
                 "CSV file: scenario,step,round,objective,joint_objective,gap,max_violation_m,holds,planned");
  app.add_option("--price-weight", price_weight,
                 "β, the weight of the neighbours' prices in the local costs (0 = split update only)")
      ->check(CLI::Range(0.0, 2.0));
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("formation_rounds", log_level);
  using namespace formation;
  model::Scenario s;
  try {
    s = model::load_scenario(scenario_path);
  } catch (const model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  for (int step : steps)
    if (step >= s.time.steps()) {
      spdlog::error("--steps {}: the mission has {} steps", step, s.time.steps());
      return 2;
    }
  sim::SwarmOptions options;
  options.rounds = closed_loop_rounds;
  options.until_settled = flight_settles;
  options.price_weight = price_weight;
  const planning::RoundLimits studied =
      until_settled ? planning::RoundLimits::settling(options.min_rounds, rounds) : planning::RoundLimits::fixed(rounds);
  std::ostringstream csv;
  csv << "scenario,step,round,objective,joint_objective,gap,max_violation_m,holds,planned\n";
  for (int step : steps) {
    const sim::OpenLoopStudy st = sim::study_rounds(s, step, studied, options);
    std::printf("%s step %d: joint objective %.6g (%s), pair rows %d collision (%d active) / %d link (%d active)\n",
                s.name.c_str(), step, st.joint_objective, st.joint_converged ? "converged" : "NOT converged",
                st.collision_rows, st.binding_collision, st.link_rows, st.binding_link);
    std::printf("  round   gap [%%]   max violation [m]   UAVs planning\n");
    for (const auto& r : st.rounds) {
      if (st.joint_converged)
        std::printf("  %5d  %8.3f  %10.3g  %16d\n", r.round, 100.0 * r.gap, r.max_violation_m, r.planned);
      else  // no joint solution to measure the gap against
        std::printf("  %5d  %8s  %10.3g  %16d\n", r.round, "-", r.max_violation_m, r.planned);
      csv << s.name << "," << step << "," << r.round << "," << r.objective << "," << st.joint_objective << ","
          << r.gap << "," << r.max_violation_m << "," << r.holds << "," << r.planned << "\n";
    }
  }
  if (!out_path.empty()) {
    try {
      model::write_text_atomically(out_path, csv.str());
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 1;
    }
  }
  return 0;
}
