// The solver against the Hock–Schittkowski set: every problem reaches the
// published optimum to 1e-6 relative with the strict preset, with both
// barrier strategies; the problems' own derivatives are checked first.

#include <gtest/gtest.h>

#include <cmath>

#include "formation/solver/derivative_checker.h"
#include "formation/solver/interior_point_solver.h"
#include "problems/hs_problems.h"

namespace formation::testing {
namespace {

using solver::BarrierStrategy;
using solver::InteriorPointSolver;
using solver::SolverSettings;

class HockSchittkowski : public ::testing::TestWithParam<TestProblem> {};

TEST_P(HockSchittkowski, DerivativesMatchFiniteDifferences) {
  auto problem = GetParam().make();
  Eigen::VectorXd x(problem->dimensions().num_variables);
  problem->initial_point(x);
  x.array() += 0.1;  // off any special point of the start
  const auto report = solver::check_derivatives(*problem, x);
  EXPECT_TRUE(report.ok) << report.summary();
}

void expect_solves(const TestProblem& tp, BarrierStrategy barrier) {
  auto problem = tp.make();
  SolverSettings settings = SolverSettings::strict();
  settings.barrier = barrier;
  InteriorPointSolver solver(settings);
  const auto result = solver.solve(*problem);
  EXPECT_TRUE(solver::succeeded(result.status)) << tp.name << ": " << result.brief_report();
  const double scale = std::max(1.0, std::abs(tp.known_optimum));
  EXPECT_NEAR(result.objective, tp.known_optimum, 1e-6 * scale)
      << tp.name << ": " << result.brief_report();
  EXPECT_LE(result.primal_residual, 1e-6) << tp.name;
}

TEST_P(HockSchittkowski, ReachesPublishedOptimumMonotone) {
  expect_solves(GetParam(), BarrierStrategy::kMonotone);
}

TEST_P(HockSchittkowski, ReachesPublishedOptimumMehrotra) {
  expect_solves(GetParam(), BarrierStrategy::kMehrotra);
}

INSTANTIATE_TEST_SUITE_P(Problems, HockSchittkowski,
                         ::testing::ValuesIn(hock_schittkowski_problems()),
                         [](const auto& test_info) { return test_info.param.name; });

TEST(HockSchittkowskiSet, HasAtLeast25Problems) {
  EXPECT_GE(hock_schittkowski_problems().size(), 25u);
}

}  // namespace
}  // namespace formation::testing
