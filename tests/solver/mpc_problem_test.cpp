// The MPC-shaped benchmark problem: exact derivatives, a safe solution, and
// the receding-horizon warm start the agents rely on.

#include "problems/mpc_problem.h"

#include <gtest/gtest.h>

#include "formation/solver/derivative_checker.h"
#include "formation/solver/interior_point_solver.h"

namespace formation::testing {
namespace {

using solver::InteriorPointSolver;
using solver::SolverSettings;

TEST(MpcProblem, HasTheSizeOfOneAgentsSubproblem) {
  MpcProblem p(single_agent_benchmark(20));
  const auto d = p.dimensions();
  EXPECT_EQ(d.num_variables, 140);
  EXPECT_EQ(d.num_equalities, 80);
  EXPECT_EQ(d.num_inequalities, 140);
}

TEST(MpcProblem, DerivativesMatchFiniteDifferences) {
  for (auto config : {single_agent_benchmark(6), six_uav_benchmark(4)}) {
    MpcProblem p(config);
    Eigen::VectorXd x(p.dimensions().num_variables);
    p.initial_point(x);
    for (int i = 0; i < x.size(); ++i) x[i] += 0.01 * std::sin(1.0 + i);  // generic point
    const auto report = solver::check_derivatives(p, x);
    EXPECT_TRUE(report.ok) << report.summary();
  }
}

TEST(MpcProblem, SolvesToASafePlan) {
  MpcProblem p(single_agent_benchmark(20));
  InteriorPointSolver solver(SolverSettings::strict());
  const auto r = solver.solve(p);
  ASSERT_EQ(r.status, solver::SolverStatus::kSolved) << r.brief_report();
  Eigen::VectorXd g(p.dimensions().num_inequalities);
  p.inequalities(r.solution.x, g);
  EXPECT_LE(g.maxCoeff(), 1e-8);  // every keep-out, separation and link constraint holds
  // The radar keep-out is active somewhere: the problem is not trivially slack.
  EXPECT_GT(r.solution.ineq_multipliers.maxCoeff(), 1e-3);
}

TEST(MpcProblem, WarmStartFromShiftedPlanConvergesFast) {
  MpcProblem p(single_agent_benchmark(20));
  InteriorPointSolver solver(SolverSettings::strict());
  const auto cold = solver.solve(p);
  ASSERT_EQ(cold.status, solver::SolverStatus::kSolved);
  MpcProblem next(p.advanced(cold.solution.x));
  const solver::PrimalDualPoint warm = p.shifted(cold.solution);
  const auto warm_result = solver.solve(next, &warm);
  const auto cold_next = InteriorPointSolver(SolverSettings::strict()).solve(next);
  ASSERT_EQ(warm_result.status, solver::SolverStatus::kSolved) << warm_result.brief_report();
  EXPECT_NEAR(warm_result.objective, cold_next.objective, 1e-6 * std::abs(cold_next.objective));
  EXPECT_LT(warm_result.iterations, cold_next.iterations);
}

TEST(MpcProblem, LongerHorizonAndJointProblemSolve) {
  for (auto config : {single_agent_benchmark(40), six_uav_benchmark(20)}) {
    MpcProblem p(config);
    InteriorPointSolver solver(SolverSettings::strict());
    const auto r = solver.solve(p);
    EXPECT_EQ(r.status, solver::SolverStatus::kSolved) << r.brief_report();
  }
}

}  // namespace
}  // namespace formation::testing
