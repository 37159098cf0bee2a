// formation_compare --scenario FILE REFERENCE_DIR DISTRIBUTED_DIR
// Puts two runs of one scenario side by side, recomputing every figure from
// their trajectory.csv files (not from their results.json): energy,
// objective, P_r, P_m, separation, connectivity, and per UAV the largest
// distance between the two tracks and when it happened.
// Exit codes: 0 done, 2 bad input (named).

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "formation/log/log.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

int main(int argc, char** argv) {
  CLI::App app{"Compare a reference run and a distributed run of the same scenario"};
  std::string scenario_path, reference_dir, distributed_dir;
  app.add_option("--scenario", scenario_path, "scenario YAML file both runs flew")->required();
  app.add_option("reference", reference_dir, "output directory of formation_reference")->required();
  app.add_option("distributed", distributed_dir, "output directory of the distributed run")->required();
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("formation_compare", log_level);
  using namespace formation;
  model::Scenario s;
  std::vector<model::TrajectoryRow> ref, dist;
  try {
    s = model::load_scenario(scenario_path);
    for (const auto& [dir, rows] : {std::pair{reference_dir, &ref}, std::pair{distributed_dir, &dist}}) {
      const std::string path = (std::filesystem::path(dir) / "trajectory.csv").string();
      if (!std::filesystem::exists(path)) {
        spdlog::error("{}: no such file", path);
        return 2;
      }
      *rows = model::read_trajectory_csv(path);
    }
  } catch (const model::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const model::MissionResults a = model::compute_results(s, ref, {}, 0, "reference");
  const model::MissionResults b = model::compute_results(s, dist, {}, 0, "distributed");
  const auto line = [](const char* what, double x, double y, bool relative) {
    if (relative)
      std::printf("%-26s %14.6g %14.6g %+9.2f %%\n", what, x, y, x != 0 ? 100.0 * (y - x) / std::abs(x) : 0.0);
    else
      std::printf("%-26s %14.6g %14.6g %+10.4g\n", what, x, y, y - x);
  };
  std::printf("%s: %d / %d steps\n", s.name.c_str(), a.steps, b.steps);
  std::printf("%-26s %14s %14s %11s\n", "", "reference", "distributed", "gap");
  // The cost the planner minimizes first (stage_cost.h), then its terms.
  line("cost", a.cost.total(), b.cost.total(), true);
  line("  tracking", a.cost.tracking, b.cost.tracking, true);
  line("  speed + turn + climb", a.cost.speed + a.cost.turn + a.cost.climb, b.cost.speed + b.cost.turn + b.cost.climb,
       true);
  line("  energy term", a.cost.energy, b.cost.energy, true);
  line("  slack", a.cost.slack, b.cost.slack, false);
  line("  missile exposure", a.cost.missile_exposure, b.cost.missile_exposure, true);
  line("energy [J]", a.energy_j, b.energy_j, true);
  line("tracking + effort", a.tracking_effort, b.tracking_effort, true);
  line("tracking RMS [m]", a.tracking_rms_m, b.tracking_rms_m, true);
  line("P_r", a.p_r.overall, b.p_r.overall, false);
  line("P_m", a.p_m.overall, b.p_m.overall, false);
  line("min separation [m]", a.min_separation_m, b.min_separation_m, false);
  line("collisions (pair-steps)", a.collisions, b.collisions, false);
  line("terrain clearance [m]", a.terrain_clearance_min_m, b.terrain_clearance_min_m, false);
  line("connected fraction", a.connected_fraction, b.connected_fraction, false);
  line("lambda2 min", a.lambda2_min, b.lambda2_min, false);
  line("link breaks", a.link_breaks, b.link_breaks, false);
  line("rounds per step (mean)", a.rounds_per_step.mean, b.rounds_per_step.mean, false);
  line("rounds per step (p99)", a.rounds_per_step.p99, b.rounds_per_step.p99, false);

  // Per UAV: the largest distance between the two tracks at equal times.
  std::map<std::pair<int, long long>, Eigen::Vector3d> at;
  const auto time_key = [](double t) { return std::llround(t * 1000.0); };
  for (const auto& r : ref) at[{r.id, time_key(r.t)}] = r.p;
  std::map<int, std::pair<double, double>> worst;  // id → (distance, t)
  for (const auto& r : dist) {
    const auto it = at.find({r.id, time_key(r.t)});
    if (it == at.end()) continue;
    const double d = (it->second - r.p).norm();
    auto& w = worst[r.id];
    if (d >= w.first) w = {d, r.t};
  }
  std::printf("\nlargest track deviation per UAV (distributed vs reference):\n");
  for (const auto& uav : s.uavs) {
    const auto it = worst.find(uav.id);
    if (it == worst.end()) {
      std::printf("  UAV %d (%s): not in both runs\n", uav.id, model::to_string(uav.role));
      continue;
    }
    std::printf("  UAV %d (%s): %.1f m at t = %.0f s\n", uav.id, model::to_string(uav.role), it->second.first,
                it->second.second);
  }
  return 0;
}
