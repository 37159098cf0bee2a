// Side-by-side benchmark of our interior-point solver and Ipopt (MUMPS) on
// the same problem definitions: the Hock–Schittkowski set and the MPC-shaped
// problems (one agent K = 20 cold and warm-started, K = 40, six UAVs jointly),
// and the formation model's own joint problem of 24 UAVs, cold, as the joint
// reference meets it at its first step.
//
// The two solvers are run interleaved, repetition by repetition, in one
// process, so machine noise hits both alike (which is also why this is a
// plain harness rather than Google Benchmark, which finishes one benchmark
// before starting the next). Prints a table and one JSON line per problem.
// A benchmark, never a test: nothing here asserts a time.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"
#include "formation/solver/interior_point_solver.h"
#include "ipopt_adapter.h"
#include "problems/hs_problems.h"
#include "problems/mpc_problem.h"

namespace formation::benchmark {
namespace {

struct Case {
  std::string name;
  std::function<std::unique_ptr<solver::NlpProblem>()> make;
  // Receding-horizon warm start: solve `make()` once cold, then time the
  // problem one step later from the shifted solution.
  bool warm = false;
  int repetitions_scale = 1;  // slow cases run fewer repetitions
  // The joint reference's solver settings instead of the shared strict ones.
  bool joint_settings = false;
};

// The first, cold joint problem of a generated formation
// (`formation_scenario --uavs N --comm-range R`): every UAV's horizon and
// every pair row in one NLP, built as formation_reference builds it.
std::unique_ptr<solver::NlpProblem> joint_problem(int uavs, double comm_range) {
  model::GeneratorOptions options;
  options.uavs = uavs;
  options.comm_range = comm_range;
  options.duration = 40;
  const model::Scenario s = model::parse_scenario(model::generate_scenario_yaml(options), "generated");
  const model::WorldSnapshot world = model::initial_world(s);
  return std::make_unique<model::FormationProblem>(model::build_centralized(world, model::Policy::kFormation));
}

struct Stats {
  double median_ms = 0.0, p90_ms = 0.0;
};

Stats summarize(std::vector<double> seconds) {
  std::sort(seconds.begin(), seconds.end());
  auto at = [&](double q) {
    const size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(seconds.size()))) - 1;
    return 1e3 * seconds[std::min(i, seconds.size() - 1)];
  };
  return {at(0.5), at(0.9)};
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const auto& tp : testing::hock_schittkowski_problems()) cases.push_back({tp.name, tp.make});
  auto mpc = [](testing::MpcProblemConfig c) {
    return [c] { return std::make_unique<testing::MpcProblem>(c); };
  };
  cases.push_back({"MPC_K20", mpc(testing::single_agent_benchmark(20))});
  cases.push_back({"MPC_K20_warm", mpc(testing::single_agent_benchmark(20)), true});
  cases.push_back({"MPC_K40", mpc(testing::single_agent_benchmark(40))});
  cases.push_back({"MPC_K40_warm", mpc(testing::single_agent_benchmark(40)), true});
  cases.push_back({"SIX_UAV_K20", mpc(testing::six_uav_benchmark(20)), false, 5});
  cases.push_back({"JOINT_24_cold", [] { return joint_problem(24, 2000); }, false, 40, true});
  return cases;
}

}  // namespace
}  // namespace formation::benchmark

int main(int argc, char** argv) {
  using namespace formation;
  CLI::App app{"Interior-point solver vs Ipopt, side by side"};
  int repetitions = 40;
  std::string filter;
  std::string json_path;
  double tolerance = 1e-8;
  app.add_option("--repetitions", repetitions, "timed solves per problem and solver")
      ->check(CLI::PositiveNumber);
  app.add_option("--filter", filter, "only problems whose name contains this");
  app.add_option("--json", json_path, "also write the JSON lines to this file");
  app.add_option("--tol", tolerance, "tolerance for both solvers")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  std::FILE* json_file = nullptr;
  if (!json_path.empty()) {
    json_file = std::fopen(json_path.c_str(), "w");
    if (!json_file) {
      std::fprintf(stderr, "solver_benchmark: cannot write %s\n", json_path.c_str());
      return 2;
    }
  }
  solver::SolverSettings settings = solver::SolverSettings::strict();
  settings.tolerance = tolerance;
  settings.acceptable_tolerance = std::max(settings.acceptable_tolerance, tolerance);

  std::printf("%-14s %5s %5s | %4s %9s %9s | %4s %9s %9s | %8s %9s %s\n", "problem", "n", "m",
              "it", "med_ms", "p90_ms", "it", "med_ms", "p90_ms", "speedup", "rel_df",
              "status (ours/ipopt)");
  std::vector<std::string> json_lines;
  for (const auto& c : benchmark::all_cases()) {
    if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
    auto problem = c.make();
    const auto dims = problem->dimensions();
    // The joint case runs as the reference runs it on a generated scenario:
    // the paper preset (C = 100, ξ = 0.01) with a central-path cold start
    // (planning::joint_solver_settings_for); Ipopt gets the same ξ.
    const double case_tolerance = c.joint_settings ? 0.01 : tolerance;
    solver::SolverSettings case_settings = settings;
    if (c.joint_settings) {
      case_settings = solver::SolverSettings::paper();
      case_settings.cold_multipliers = solver::ColdMultipliers::kCentralPath;
    }
    solver::InteriorPointSolver ours(case_settings);
    benchmark::IpoptRunner ipopt(case_tolerance);

    std::unique_ptr<solver::NlpProblem> timed = std::move(problem);
    solver::PrimalDualPoint warm;
    if (c.warm) {
      auto* mpc = dynamic_cast<testing::MpcProblem*>(timed.get());
      const auto first = ours.solve(*mpc);
      warm = mpc->shifted(first.solution);
      timed = std::make_unique<testing::MpcProblem>(mpc->advanced(first.solution.x));
    }
    const solver::PrimalDualPoint* warm_ptr = c.warm ? &warm : nullptr;

    std::vector<double> t_ours, t_ipopt;
    solver::SolverResult r_ours;
    benchmark::IpoptOutcome r_ipopt;
    const int reps = std::max(3, repetitions / c.repetitions_scale);
    for (int rep = 0; rep < reps; ++rep) {
      r_ours = ours.solve(*timed, warm_ptr);
      t_ours.push_back(r_ours.timings.total_s);
      r_ipopt = ipopt.solve(*timed, warm_ptr);
      t_ipopt.push_back(r_ipopt.seconds);
    }
    const auto so = benchmark::summarize(t_ours), si = benchmark::summarize(t_ipopt);
    const double rel_df =
        std::abs(r_ours.objective - r_ipopt.objective) / std::max(1.0, std::abs(r_ipopt.objective));
    const double speedup = si.median_ms / so.median_ms;
    std::printf("%-14s %5d %5d | %4d %9.4f %9.4f | %4d %9.4f %9.4f | %7.1fx %9.1e %s/%s\n",
                c.name.c_str(), dims.num_variables, dims.num_equalities + dims.num_inequalities,
                r_ours.iterations, so.median_ms, so.p90_ms, r_ipopt.iterations, si.median_ms,
                si.p90_ms, speedup, rel_df, solver::to_string(r_ours.status), r_ipopt.status.c_str());
    nlohmann::json j = {{"problem", c.name},
                        {"n", dims.num_variables},
                        {"m_eq", dims.num_equalities},
                        {"m_ineq", dims.num_inequalities},
                        {"repetitions", reps},
                        {"ours", {{"status", solver::to_string(r_ours.status)},
                                  {"iterations", r_ours.iterations},
                                  {"objective", r_ours.objective},
                                  {"median_ms", so.median_ms},
                                  {"p90_ms", so.p90_ms}}},
                        {"ipopt", {{"status", r_ipopt.status},
                                   {"iterations", r_ipopt.iterations},
                                   {"objective", r_ipopt.objective},
                                   {"median_ms", si.median_ms},
                                   {"p90_ms", si.p90_ms}}},
                        {"speedup_vs_ipopt", speedup},
                        {"objective_rel_diff", rel_df}};
    json_lines.push_back(j.dump());
  }
  std::printf("\n");
  for (const auto& line : json_lines) {
    std::printf("%s\n", line.c_str());
    if (json_file) std::fprintf(json_file, "%s\n", line.c_str());
  }
  if (json_file) std::fclose(json_file);
  return 0;
}
