#include "formation/planning/round_problem.h"

#include <algorithm>
#include <cmath>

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
    const bool link = problem.link_rows.count(r) > 0;
    if (row.kind == model::RowKind::kHalfSpace && link) row.elastic = model::Elastic::kOnThreatSlack;
    if (attempt == 3 && row.kind == model::RowKind::kHalfSpace && !link)
      row.elastic = model::Elastic::kOnFallbackSlack;
    if (attempt == 3 && problem.collision_guard_rows.count(r)) {
      // A pin or cone yields with the collision splits, on their slack and
      // in their unit: split_scale metres past its boundary per unit.
      row.elastic = model::Elastic::kOnFallbackSlack;
      row.scale = (row.kind == model::RowKind::kBall ? 2.0 : 1.0) * problem.split_scale / row.bound;
    }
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
  problem.inequalities(problem.without_slack(solution), g);
  const auto& rows = problem.data().rows;
  for (size_t r = 0; r < rows.size(); ++r) {
    const model::InequalityRow& row = rows[r];
    const double unscaled = g[static_cast<int>(r)] * row.scale;
    switch (row.kind) {
      case model::RowKind::kHalfSpace: {
        double& worst = is_link_split(row) ? out.link_m : out.collision_m;
        worst = std::max(worst, unscaled);
        break;
      }
      case model::RowKind::kBall:  // elastic: a pin (a link's reach ball stays rigid)
        // ‖p − P‖²/b² − 1 = unscaled: the distance past the pin.
        if (row.elastic != model::Elastic::kRigid && unscaled > 0)
          out.collision_m = std::max(out.collision_m, row.bound * (std::sqrt(unscaled + 1) - 1));
        break;
      case model::RowKind::kAwayCone:
        if (row.elastic != model::Elastic::kRigid) out.collision_m = std::max(out.collision_m, unscaled * row.bound);
        break;
      default:
        break;
    }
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
