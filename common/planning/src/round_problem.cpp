#include "formation/planning/round_problem.h"

#include <algorithm>

#include "formation/model/problem_builder.h"

namespace formation::planning {

bool is_link_split(const model::InequalityRow& row) {
  return row.kind == model::RowKind::kHalfSpace && row.tag.kind == model::RowKind::kBall;
}

model::FormationProblemData attempt_rows(const RoundProblem& problem, int attempt) {
  if (attempt < 2) return problem.data;
  model::FormationProblemData d = problem.data;
  d.rows.clear();
  for (size_t r = 0; r < problem.data.rows.size(); ++r) {
    model::InequalityRow row = problem.data.rows[r];
    if (row.kind == model::RowKind::kLateral && attempt == 3) continue;
    if (row.kind == model::RowKind::kHalfSpace) row.elastic = problem.link_rows.count(r) > 0 || attempt == 3;
    d.rows.push_back(row);
  }
  return d;
}

LadderSolve solve_with_fallbacks(solver::InteriorPointSolver& solver, const RoundProblem& problem,
                                 const WarmStart* warm, RoundReport& report) {
  LadderSolve out;
  const bool has_links = !problem.link_rows.empty();
  for (int attempt = 0; attempt < 4 && !report.usable; ++attempt) {
    if (attempt == 1 && !warm) continue;  // the first one was cold already
    if (attempt == 2 && !has_links) continue;
    out.problem = std::make_unique<model::FormationProblem>(attempt_rows(problem, attempt));
    solver::PrimalDualPoint start;
    const bool warm_now = warm && (attempt == 0 || (attempt >= 2 && problem.guarded));
    if (warm_now) start = model::map_warm_start(*warm->problem, *warm->solution, *out.problem, warm->shift);
    out.result = solver.solve(*out.problem, warm_now ? &start : nullptr);
    report.solved = true;
    report.status = out.result.status;
    report.iterations += out.result.iterations;
    report.solve_ms += out.result.timings.total_s * 1e3;
    report.outcome = outcome_of(out.result);
    report.usable = report.outcome != SolveOutcome::kFailed;
    report.fallback = attempt;
  }
  return out;
}

SplitShortfall split_shortfall(model::FormationProblem& problem, const Eigen::VectorXd& solution) {
  SplitShortfall out;
  Eigen::VectorXd g(problem.dimensions().num_inequalities);
  Eigen::VectorXd x = solution;
  for (int k = 0; k < problem.horizon(); ++k) x[problem.var(k, 0) + model::FormationProblem::kE] = 0;
  problem.inequalities(x, g);
  const auto& rows = problem.data().rows;
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].kind != model::RowKind::kHalfSpace) continue;
    double& worst = is_link_split(rows[r]) ? out.link_m : out.collision_m;
    worst = std::max(worst, g[static_cast<int>(r)] * rows[r].scale);
  }
  return out;
}

void read_prices(const model::FormationProblem& problem, const solver::PrimalDualPoint& solution,
                 const RoundProblem& round, double cap, std::map<CouplingKey, std::vector<double>>& prices) {
  const int K = problem.horizon();
  for (auto& [key, v] : prices) v.assign(K, 0.0);
  const auto& rows = problem.data().rows;
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto of = round.coupling_row.find({rows[r].tag, rows[r].stage});
    if (of == round.coupling_row.end()) continue;
    const double lambda = solution.ineq_multipliers[static_cast<int>(r)];
    // Per metre of the unscaled constraint: the half-space row is divided by its scale.
    prices[of->second][rows[r].stage] = std::min(cap, lambda / rows[r].scale);
  }
}

}  // namespace formation::planning
