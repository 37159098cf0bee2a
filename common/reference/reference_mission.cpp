#include "reference_mission.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "formation/model/formation_problem.h"
#include "formation/model/vehicle.h"
#include "formation/mission/fault_state.h"
#include "formation/planning/local_planner.h"
#include "formation/solver/interior_point_solver.h"

namespace formation::reference {

using model::Plan;
using model::VehicleState;

namespace {
// Lists the constraints a plan violates (verbose mode): what kept a solve
// from converging.
void report_violations(model::FormationProblem& problem, const Eigen::VectorXd& x) {
  const auto dims = problem.dimensions();
  Eigen::VectorXd g(dims.num_inequalities), h(dims.num_equalities);
  problem.inequalities(x, g);
  problem.equalities(x, h);
  int shown = 0;
  for (int r = 0; r < g.size() && shown < 5; ++r)
    if (g[r] > 1e-4) {
      const auto& row = problem.data().rows[r];
      spdlog::debug("    violated {} stage {} vehicle {} (id {}): g = {:.3g}", model::to_string(row.kind), row.stage,
                    row.vehicle, problem.data().vehicles[row.vehicle].id, g[r]);
      ++shown;
    }
  if (h.size() > 0 && h.lpNorm<Eigen::Infinity>() > 1e-4)
    spdlog::debug("    dynamics residual {:.3g}", h.lpNorm<Eigen::Infinity>());
}
}  // namespace

// Every backbone link elastic: d²/R² − 1 <= e, with the vehicle's e of the
// stage, priced in the cost as the terrain and keep-out rows are. The e is
// shared with them, so a stretched link relaxes that stage's terrain and
// keep-out rows by as much, relatively, and a UAV already inside a keep-out
// may stretch its links as far at no cost (docs/model.md). A factor on the
// link's e (tried: 0.01) prices the stretch higher but relaxes the other
// rows a hundredfold more; on the 24-UAV suite mission it gave the same
// 89 m stretch, and then failed itself from t = 141 s.
std::unique_ptr<model::FormationProblem> with_elastic_links(const model::FormationProblem& problem) {
  model::FormationProblemData data = problem.data();
  bool any = false;
  for (auto& row : data.rows)
    if (row.kind == model::RowKind::kPairLink) {
      row.elastic = model::Elastic::kOnThreatSlack;
      any = true;
    }
  return any ? std::make_unique<model::FormationProblem>(std::move(data)) : nullptr;
}

double longest_link_shortfall(const model::FormationProblem& problem, const Eigen::VectorXd& x) {
  double worst = 0;
  for (const auto& row : problem.data().rows) {
    if (row.kind != model::RowKind::kPairLink) continue;
    const double d = (problem.position(x, row.stage, row.vehicle) - problem.position(x, row.stage, row.other)).norm();
    worst = std::max(worst, d - row.bound);
  }
  return worst;
}

MissionLog run_reference_mission(const model::Scenario& s, const MissionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MissionLog log;
  const int n = static_cast<int>(s.uavs.size());
  const int steps = options.max_steps >= 0 ? std::min(options.max_steps, s.time.steps()) : s.time.steps();
  const double dt = s.time.dt;
  model::WorldSnapshot initial = model::initial_world(s);
  std::vector<VehicleState> states = std::move(initial.states);
  std::vector<Plan> plans = std::move(initial.plans);
  solver::InteriorPointSolver solver(planning::joint_solver_settings_for(s));
  std::unique_ptr<model::FormationProblem> previous;
  solver::PrimalDualPoint previous_solution;
  mission::FaultState faults(s, options.reconfigure);
  model::Scenario flown = s;  // under the assignment in force
  std::vector<bool> applied(s.faults.size(), false);

  for (int step = 0; step < steps; ++step) {
    const double t = step * dt;
    if (options.progress) {
      int alive = 0;
      for (const auto& st : states) alive += st.alive;
      options.progress(step, alive);
    }
    for (size_t f = 0; f < s.faults.size(); ++f) {
      if (applied[f] || s.faults[f].at > t + 1e-9) continue;
      applied[f] = true;
      const std::string refusal = faults.apply(s.faults[f]);
      if (refusal.empty() && s.faults[f].kind == "kill_uav") states[s.uav_index(s.faults[f].uavs[0])].alive = false;
      log.events.push_back({t, step, "scenario", mission::describe(s.faults[f]),
                            refusal.empty() ? "applied" : "refused: " + refusal});
    }
    if (auto a = faults.take_new_assignment()) {
      mission::apply_assignment(*a, flown);
      log.events.push_back({t, step, "reconfiguration", "epoch " + std::to_string(a->epoch), mission::describe(*a)});
      previous.reset();  // other vehicles, other rows
    }
    model::WorldSnapshot world{&flown, t, states, plans};
    const mission::Radio& radio = faults.radio();
    auto problem = std::make_unique<model::FormationProblem>(model::build_centralized(
        world, options.policy, [&](int a, int b) { return !radio.is_cut(a, b); }));
    solver::PrimalDualPoint warm;
    if (previous) warm = model::map_warm_start(*previous, previous_solution, *problem, 1);
    solver::SolverResult result = solver.solve(*problem, previous ? &warm : nullptr);
    double solve_ms = result.timings.total_s * 1e3;
    if (planning::outcome_of(result) == planning::SolveOutcome::kFailed) {
      // The link fallback, as the agents' ladder has one (round_problem.h):
      // connectivity yields to feasibility. Where a link and the hard rows
      // (dynamics bounds, separation) cannot all be met the solve fails
      // with multipliers growing without bound; with the links elastic it
      // finds a plan that weighs the stretch against the cost, flown rather
      // than the previous plan shifted.
      if (auto elastic = with_elastic_links(*problem)) {
        solver::PrimalDualPoint elastic_warm;
        if (previous) elastic_warm = model::map_warm_start(*previous, previous_solution, *elastic, 1);
        solver::SolverResult fallback = solver.solve(*elastic, previous ? &elastic_warm : nullptr);
        solve_ms += fallback.timings.total_s * 1e3;
        const bool used = planning::outcome_of(fallback) != planning::SolveOutcome::kFailed;
        log.events.push_back({t, step, "reference", "link fallback after " + std::string(solver::to_string(result.status)),
                              used ? fmt::format("{}; longest link {:.1f} m over its bound",
                                                 solver::to_string(fallback.status),
                                                 longest_link_shortfall(*elastic, fallback.solution.x))
                                   : std::string("failed: ") + solver::to_string(fallback.status)});
        if (used) {
          ++log.link_fallbacks;
          problem = std::move(elastic);
          result = std::move(fallback);
        }
      }
    }
    const planning::SolveOutcome outcome = planning::outcome_of(result);
    planning::count_solve(log.solver, solve_ms, outcome);
    const bool ok = outcome != planning::SolveOutcome::kFailed;
    if (options.verbose) {
      spdlog::debug("t={:6.1f} {}", t, result.brief_report());
      report_violations(*problem, result.solution.x);
    }

    for (int v = 0; v < problem->num_vehicles(); ++v) {
      const int u = problem->data().vehicles[v].uav_index;
      if (ok) plans[u] = model::plan_of(*problem, result.solution.x, v, t);
    }
    for (int u = 0; u < n; ++u) {
      if (!states[u].alive) continue;  // killed: no longer flown
      model::TrajectoryRow row;
      row.t = t;
      row.id = s.uavs[u].id;
      row.p = states[u].position();
      row.psi = states[u].pose[3];
      row.role = s.uavs[u].role;
      row.alive = states[u].alive;
      mission::record_assignment(flown.uavs[u], faults.assignment().epoch, row);
      const model::Control c = model::saturate(plans[u].controls.front(), states[u], s.limits);
      row.v = c.v;
      row.omega = c.omega;
      row.vz = c.vz;
      log.trajectory.push_back(row);
      states[u] = model::step(states[u], c, dt);
      plans[u] = model::shift_plan(plans[u], dt);
    }
    if (ok) {
      previous = std::move(problem);
      previous_solution = result.solution;
    } else {
      previous.reset();
    }
  }
  log.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return log;
}

}  // namespace formation::reference
