// One UAV flies the MPC-shaped benchmark scenario in closed loop: the
// solver alone, without the formation. Every step it
// solves its K-stage problem with the interior-point solver, warm-started
// from the previous plan shifted by one stage, applies the first control,
// and moves on. Prints one line per step and writes what was flown.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "formation/solver/interior_point_solver.h"
#include "problems/mpc_problem.h"

int main(int argc, char** argv) {
  using namespace formation;
  CLI::App app{"Receding-horizon demo of the primal-dual interior-point solver"};
  int steps = 40;
  int horizon = 20;
  std::string out_dir = "out/solver-demo";
  app.add_option("--steps", steps, "closed-loop steps (dt = 1 s)")->check(CLI::Range(1, 10000));
  app.add_option("--horizon", horizon, "MPC horizon K")->check(CLI::Range(2, 200));
  app.add_option("--out", out_dir, "directory for trajectory.csv");
  CLI11_PARSE(app, argc, argv);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const std::filesystem::path csv_path = std::filesystem::path(out_dir) / "trajectory.csv";
  const std::filesystem::path tmp_path = csv_path.string() + ".tmp";
  std::ofstream csv(tmp_path);
  if (ec || !csv) {
    std::fprintf(stderr, "receding_horizon_demo: cannot write %s\n", csv_path.c_str());
    return 2;
  }
  csv << "t,px,py,pz,psi,v,omega,vz,iterations,solve_ms,status\n";

  testing::MpcProblem problem(testing::single_agent_benchmark(horizon));
  solver::InteriorPointSolver solver(solver::SolverSettings::strict());
  solver::PrimalDualPoint warm;
  bool have_warm = false;
  int failures = 0;
  double total_ms = 0.0;
  for (int t = 0; t < steps; ++t) {
    const auto result = solver.solve(problem, have_warm ? &warm : nullptr);
    const bool ok = solver::succeeded(result.status);
    failures += ok ? 0 : 1;
    total_ms += result.timings.total_s * 1e3;
    const Eigen::VectorXd& x = result.solution.x;
    // First stage: control (v, ω, v_z) and the state it leads to.
    std::printf("t=%3d  %s  %s  pos (%.1f, %.1f, %.1f)\n", t, ok ? "ok " : "BAD",
                result.brief_report().c_str(), x[3], x[4], x[5]);
    csv << t + 1 << ',' << x[3] << ',' << x[4] << ',' << x[5] << ',' << x[6] << ',' << x[0]
        << ',' << x[1] << ',' << x[2] << ',' << result.iterations << ','
        << result.timings.total_s * 1e3 << ',' << solver::to_string(result.status) << '\n';
    warm = problem.shifted(result.solution);
    have_warm = ok;
    problem = testing::MpcProblem(problem.advanced(x));
  }
  csv.close();
  std::filesystem::rename(tmp_path, csv_path, ec);
  std::printf("\n%d steps, %d failed solves, mean solve %.3f ms; trajectory in %s\n", steps,
              failures, total_ms / steps, csv_path.c_str());
  return failures == 0 ? 0 : 1;
}
