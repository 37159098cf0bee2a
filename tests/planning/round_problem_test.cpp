// The pieces of a round's solve (round_problem.h), each on a real local
// problem of the paper mission: which rows each rung of the fallback ladder
// makes elastic, the ladder itself on a problem whose split rows cannot all
// be met, the shortfall it then reports, and the prices read off the rows.
#include "formation/planning/round_problem.h"

#include <gtest/gtest.h>

#include "formation/model/problem_builder.h"
#include "formation/planning/local_planner.h"
#include "paper_scenario.h"

namespace formation::planning {
namespace {

// UAV 0's local problem at t = 0, with one collision split row, one link
// split row and its lateral row at stage `k`.
struct Fixture {
  Fixture() : s(fixtures::paper()) {
    const model::WorldSnapshot w = model::initial_world(s);
    here = w.plans[0].positions[k];
    problem.data = model::build_local(w, 0, {1, 2}, model::Policy::kFormation);
    model::InequalityRow collision;
    collision.kind = model::RowKind::kHalfSpace;
    collision.stage = k;
    collision.point = Eigen::Vector3d::UnitX();
    collision.bound = here.x() + 50;  // met by 50 m
    collision.scale = s.safety.d_min;
    collision.tag = model::row_tag(model::RowKind::kHalfSpace, s.uavs[0].id, s.uavs[1].id);
    problem.coupling_row[{collision.tag, k}] = {s.uavs[1].id, CouplingKind::kCollision};
    problem.data.rows.push_back(collision);
    model::InequalityRow link = collision;
    link.point = Eigen::Vector3d::UnitY();
    link.bound = here.y() + 80;
    link.tag = model::row_tag(model::RowKind::kBall, s.uavs[0].id, s.uavs[2].id);
    problem.coupling_row[{link.tag, k}] = {s.uavs[2].id, CouplingKind::kLink};
    problem.link_rows.insert(problem.data.rows.size());
    problem.data.rows.push_back(link);
    model::InequalityRow lateral;
    lateral.kind = model::RowKind::kLateral;
    lateral.stage = k;
    lateral.point = here;
    lateral.axis = Eigen::Vector3d::UnitY();
    lateral.bound = 400;
    lateral.tag = model::row_tag(model::RowKind::kLateral, s.uavs[0].id, s.uavs[2].id);
    problem.link_rows.insert(problem.data.rows.size());
    problem.data.rows.push_back(lateral);
  }
  // The index of the first row of `kind` in `rows`.
  static int first(const std::vector<model::InequalityRow>& rows, model::RowKind kind, bool link) {
    for (size_t r = 0; r < rows.size(); ++r)
      if (rows[r].kind == kind && (kind != model::RowKind::kHalfSpace || is_link_split(rows[r]) == link))
        return static_cast<int>(r);
    return -1;
  }
  model::Scenario s;
  static constexpr int k = 3;
  Eigen::Vector3d here;
  RoundProblem problem;
};

TEST(FallbackLadder, EachRungMakesElasticWhatItSays) {
  Fixture f;
  const auto collision_of = [](const model::FormationProblemData& d) {
    return d.rows[Fixture::first(d.rows, model::RowKind::kHalfSpace, false)];
  };
  const auto link_of = [](const model::FormationProblemData& d) {
    return d.rows[Fixture::first(d.rows, model::RowKind::kHalfSpace, true)];
  };
  for (int attempt : {0, 1}) {
    const auto d = attempt_rows(f.problem, attempt);
    EXPECT_EQ(d.rows.size(), f.problem.data.rows.size());
    EXPECT_EQ(collision_of(d).elastic, model::Elastic::kRigid);
    EXPECT_EQ(link_of(d).elastic, model::Elastic::kRigid);
  }
  const auto two = attempt_rows(f.problem, 2);
  EXPECT_EQ(collision_of(two).elastic, model::Elastic::kRigid) << "safety before connectivity";
  EXPECT_EQ(link_of(two).elastic, model::Elastic::kOnThreatSlack);
  EXPECT_GE(Fixture::first(two.rows, model::RowKind::kLateral, false), 0) << "the trust region stays";
  const auto three = attempt_rows(f.problem, 3);
  EXPECT_EQ(collision_of(three).elastic, model::Elastic::kOnFallbackSlack) << "a separation is not the threats' to relax";
  EXPECT_EQ(link_of(three).elastic, model::Elastic::kOnThreatSlack);
  EXPECT_EQ(Fixture::first(three.rows, model::RowKind::kLateral, false), -1);
  EXPECT_EQ(three.rows.size(), f.problem.data.rows.size() - 1);
}

TEST(FallbackLadder, ASplitThatCannotBeMetIsFlownElasticAndItsShortfallMeasured) {
  Fixture f;
  // Stage k 5 km behind where the UAV can be: no hard solve exists.
  const int c = Fixture::first(f.problem.data.rows, model::RowKind::kHalfSpace, false);
  f.problem.data.rows[c].bound = f.here.x() - 5000;
  solver::InteriorPointSolver solver(solver_settings_for(f.s));
  RoundReport report;
  LadderSolve solved = solve_with_fallbacks(solver, f.problem, nullptr, report);
  ASSERT_TRUE(report.usable);
  EXPECT_EQ(report.fallback, 3) << "0 failed, 1 skipped (no warm start), 2 kept the collision row hard";
  const SplitShortfall missed = split_shortfall(*solved.problem, solved.result.solution.x);
  const double x_k = solved.problem->position(solved.result.solution.x, Fixture::k, 0).x();
  EXPECT_NEAR(missed.collision_m, x_k - (f.here.x() - 5000), 1e-6);
  EXPECT_GT(missed.collision_m, 1000.0);
  EXPECT_DOUBLE_EQ(missed.link_m, 0.0) << "the link row is met";
}

// A guarded neighbour's pin at stage k and another neighbour's collision
// split 3 m behind it: no hard solve exists. The last rung gives up both
// on the stage's one fallback slack, both rows in units of d_min, so they
// end at the same value: the split δ_s past, the pin δ_p past with
// δ_p + δ_p²/(2·0.25 m) = δ_s (its row is quadratic; metre for metre at its
// boundary), and δ_p + δ_s ≥ 2.75 m: δ_p ≥ 0.78 m (0.86 m here: the
// keep-out pulls the stage sideways). With the pin in its own units
// (0.25 m to the unit) it would hold to a few millimetres and the split
// take all of it. UAV 0 starts inside a radar's range, so its threat slack
// e is large: the separation is not relaxed by it.
TEST(FallbackLadder, ThePinAndTheSplitYieldOnOneSlackInMetres) {
  Fixture f;
  const int c = Fixture::first(f.problem.data.rows, model::RowKind::kHalfSpace, false);
  f.problem.data.rows[c].bound = f.here.x() - 3;
  model::InequalityRow pin;
  pin.kind = model::RowKind::kBall;
  pin.stage = Fixture::k;
  pin.point = f.here;
  pin.bound = kPinRadius;
  pin.tag = model::row_tag(model::RowKind::kBall, f.s.uavs[0].id, f.s.uavs[3].id);
  f.problem.collision_guard_rows.insert(f.problem.data.rows.size());
  f.problem.data.rows.push_back(pin);
  f.problem.guarded = true;
  f.problem.split_scale = f.s.safety.d_min;

  const auto three = attempt_rows(f.problem, 3);
  const model::InequalityRow& elastic_pin = three.rows.back();
  EXPECT_EQ(elastic_pin.elastic, model::Elastic::kOnFallbackSlack);
  EXPECT_DOUBLE_EQ(elastic_pin.scale, 2 * f.s.safety.d_min / kPinRadius);

  solver::InteriorPointSolver solver(solver_settings_for(f.s));
  RoundReport report;
  LadderSolve solved = solve_with_fallbacks(solver, f.problem, nullptr, report);
  ASSERT_TRUE(report.usable);
  EXPECT_EQ(report.fallback, 3);
  const model::FormationProblem& problem = *solved.problem;
  const Eigen::VectorXd& x = solved.result.solution.x;
  ASSERT_TRUE(problem.has_fallback_slack());
  EXPECT_GT(x[problem.var(Fixture::k, 0) + model::FormationProblem::kE], 0.1) << "the keep-out's e, not the pin's";
  const Eigen::Vector3d p_k = problem.position(x, Fixture::k, 0);
  const double past_pin = (p_k - f.here).norm() - kPinRadius;
  const double past_split = p_k.x() - (f.here.x() - 3);
  EXPECT_GE(past_pin + past_split, 2.75 - 1e-6) << "the gap between them";
  EXPECT_NEAR(past_pin + past_pin * past_pin / (2 * kPinRadius), past_split, 0.01) << "the same value of both rows";
  EXPECT_GT(past_pin, 0.7);
  EXPECT_NEAR(x[problem.fallback_slack(Fixture::k, 0)] * f.s.safety.d_min, past_split, 0.01);
  const SplitShortfall missed = split_shortfall(*solved.problem, x);
  EXPECT_NEAR(missed.collision_m, past_split, 1e-6);
}

TEST(FallbackLadder, AFeasibleRoundSolvesOnTheFirstRung) {
  Fixture f;
  solver::InteriorPointSolver solver(solver_settings_for(f.s));
  RoundReport report;
  solve_with_fallbacks(solver, f.problem, nullptr, report);
  EXPECT_TRUE(report.usable);
  EXPECT_EQ(report.fallback, 0);
  EXPECT_GT(report.iterations, 0);
}

TEST(RoundPrices, AreTheSplitRowsMultipliersPerMetreCapped) {
  Fixture f;
  model::FormationProblem problem(f.problem.data);
  solver::PrimalDualPoint solution;
  solution.ineq_multipliers = Eigen::VectorXd::Zero(problem.dimensions().num_inequalities);
  const int c = Fixture::first(problem.data().rows, model::RowKind::kHalfSpace, false);
  const int l = Fixture::first(problem.data().rows, model::RowKind::kHalfSpace, true);
  solution.ineq_multipliers[c] = 2.0 * f.s.safety.d_min;  // 2 per metre
  solution.ineq_multipliers[l] = 1e6;                     // above the cap
  const CouplingKey collision{f.s.uavs[1].id, CouplingKind::kCollision};
  const CouplingKey link{f.s.uavs[2].id, CouplingKind::kLink};
  const CouplingKey other{f.s.uavs[3].id, CouplingKind::kCollision};
  std::map<CouplingKey, std::vector<double>> prices{{collision, {}}, {link, {}}, {other, {9, 9}}};
  read_prices(problem, solution, f.problem, /*cap=*/5.0, prices);
  for (const auto& [key, v] : prices) ASSERT_EQ(v.size(), static_cast<size_t>(f.s.time.horizon));
  EXPECT_DOUBLE_EQ(prices[collision][Fixture::k], 2.0);
  EXPECT_DOUBLE_EQ(prices[link][Fixture::k], 5.0);
  EXPECT_DOUBLE_EQ(prices[collision][0], 0.0) << "no row at stage 0";
  for (double p : prices[other]) EXPECT_DOUBLE_EQ(p, 0.0) << "a coupling without rows costs nothing";
}

}  // namespace
}  // namespace formation::planning
