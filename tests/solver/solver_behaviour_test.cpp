// How the solver behaves beyond "it converges": infeasible, unbounded and
// NaN-producing problems, bad input, limits, warm starts, determinism,
// symbolic reuse, and the paper's preset and merit function.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "formation/solver/interior_point_solver.h"
#include "problems/autodiff_problem.h"
#include "problems/hs_problems.h"

namespace formation::testing {
namespace {

using solver::InteriorPointSolver;
using solver::SolverSettings;
using solver::SolverStatus;

template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// x² + 1 = 0 has no real solution.
struct InfeasibleEquality {
  static constexpr int kVariables = 2, kEqualities = 1, kInequalities = 0;
  static std::vector<double> start() { return {1.0, 0.5}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    f = x[0] * x[0] + x[1] * x[1];
    h[0] = x[0] * x[0] + 1.0;
  }
};

// x >= 0 (bounds) with x1 + x2 <= -1: the violation is smallest at the bound.
struct InfeasibleWithBounds {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {1.0, 1.0}; }
  static std::vector<double> lower() { return {0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    f = (x[0] - 1.0) * (x[0] - 1.0) + x[1];
    g[0] = x[0] + x[1] + 1.0;
  }
};

// min −x1 − x2 over x >= 0 with x1 − x2 <= 1: unbounded along x1 = x2.
struct Unbounded {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {1.0, 1.0}; }
  static std::vector<double> lower() { return {0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    f = -x[0] - x[1];
    g[0] = x[0] - x[1] - 1.0;
  }
};

// sqrt(x) is NaN for x < 0, where a full Newton step from x0 = 4 lands; no
// bound tells the solver so. The minimizer of (x − 1)² + sqrt(x) is ≈ 0.5.
struct NanOutsideDomain {
  static constexpr int kVariables = 1, kEqualities = 0, kInequalities = 0;
  static std::vector<double> start() { return {4.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>&) {
    using std::sqrt;
    f = 10.0 * (x[0] - 1.0) * (x[0] - 1.0) + sqrt(x[0]) - 30.0 * x[0];
  }
};

// NaN at the starting point itself.
struct NanAtStart {
  static constexpr int kVariables = 1, kEqualities = 0, kInequalities = 0;
  static std::vector<double> start() { return {-1.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>&) {
    using std::sqrt;
    f = sqrt(x[0]);
  }
};

// Forwards to HS071 but lets a test corrupt one aspect of the problem.
class CorruptedProblem final : public solver::NlpProblem {
 public:
  enum class Fault { kLowerAboveUpper, kPatternOutOfRange, kHessianUpperTriangle, kNanStart };
  explicit CorruptedProblem(Fault fault) : fault_(fault), base_(find_test_problem("HS071")->make()) {}
  solver::ProblemDimensions dimensions() const override { return base_->dimensions(); }
  void variable_bounds(Eigen::Ref<Eigen::VectorXd> l, Eigen::Ref<Eigen::VectorXd> u) const override {
    base_->variable_bounds(l, u);
    if (fault_ == Fault::kLowerAboveUpper) l[2] = u[2] + 1.0;
  }
  void initial_point(Eigen::Ref<Eigen::VectorXd> x) const override {
    base_->initial_point(x);
    if (fault_ == Fault::kNanStart) x[1] = std::nan("");
  }
  solver::SparsityPattern equality_jacobian_pattern() const override {
    auto p = base_->equality_jacobian_pattern();
    if (fault_ == Fault::kPatternOutOfRange) p.cols[0] = 99;
    return p;
  }
  solver::SparsityPattern inequality_jacobian_pattern() const override {
    return base_->inequality_jacobian_pattern();
  }
  solver::SparsityPattern hessian_pattern() const override {
    auto p = base_->hessian_pattern();
    if (fault_ == Fault::kHessianUpperTriangle) std::swap(p.rows[1], p.cols[1]);
    return p;
  }
  bool objective(const Eigen::VectorXd& x, double& v) override { return base_->objective(x, v); }
  bool gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) override { return base_->gradient(x, g); }
  bool equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) override { return base_->equalities(x, h); }
  bool inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) override { return base_->inequalities(x, g); }
  bool equality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override { return base_->equality_jacobian(x, v); }
  bool inequality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override { return base_->inequality_jacobian(x, v); }
  bool hessian(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& w, const Eigen::VectorXd& l,
               Eigen::Ref<Eigen::VectorXd> v) override { return base_->hessian(x, s, w, l, v); }

 private:
  Fault fault_;
  std::unique_ptr<solver::NlpProblem> base_;
};

solver::SolverResult solve_strict(solver::NlpProblem& p) {
  InteriorPointSolver solver(SolverSettings::strict());
  return solver.solve(p);
}

TEST(Infeasibility, EqualityWithoutRealSolutionIsLocallyInfeasible) {
  AutoDiffProblem<InfeasibleEquality> p;
  const auto r = solve_strict(p);
  EXPECT_EQ(r.status, SolverStatus::kLocallyInfeasible) << r.brief_report();
  EXPECT_NEAR(r.primal_residual, 1.0, 1e-4);  // x1 -> 0: violation 1 is the minimum
}

TEST(Infeasibility, InequalityAgainstBoundsIsLocallyInfeasible) {
  AutoDiffProblem<InfeasibleWithBounds> p;
  const auto r = solve_strict(p);
  EXPECT_EQ(r.status, SolverStatus::kLocallyInfeasible) << r.brief_report();
  EXPECT_NEAR(r.primal_residual, 1.0, 1e-3);
}

TEST(Unboundedness, UnboundedObjectiveIsDiverging) {
  AutoDiffProblem<Unbounded> p;
  const auto r = solve_strict(p);
  EXPECT_EQ(r.status, SolverStatus::kDiverging) << r.brief_report();
}

TEST(EvaluationErrors, NanAtTrialPointShortensTheStep) {
  AutoDiffProblem<NanOutsideDomain> p;
  const auto r = solve_strict(p);
  ASSERT_EQ(r.status, SolverStatus::kSolved) << r.brief_report();
  EXPECT_GT(r.solution.x[0], 0.0);
  // Stationarity of 10(x−1)² + sqrt(x) − 30x.
  const double x = r.solution.x[0];
  EXPECT_NEAR(20.0 * (x - 1.0) + 0.5 / std::sqrt(x) - 30.0, 0.0, 1e-6);
}

TEST(EvaluationErrors, NanAtStartIsReported) {
  AutoDiffProblem<NanAtStart> p;
  const auto r = solve_strict(p);
  EXPECT_EQ(r.status, SolverStatus::kEvaluationError);
  EXPECT_NE(r.message.find("objective"), std::string::npos) << r.message;
}

struct FaultCase {
  CorruptedProblem::Fault fault;
  const char* expected_message_part;
};

class InvalidInput : public ::testing::TestWithParam<FaultCase> {};

TEST_P(InvalidInput, IsRejectedWithAMessage) {
  CorruptedProblem p(GetParam().fault);
  const auto r = solve_strict(p);
  EXPECT_EQ(r.status, SolverStatus::kInvalidProblem) << r.brief_report();
  EXPECT_NE(r.message.find(GetParam().expected_message_part), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(
    Faults, InvalidInput,
    ::testing::Values(FaultCase{CorruptedProblem::Fault::kLowerAboveUpper, "lower bound"},
                      FaultCase{CorruptedProblem::Fault::kPatternOutOfRange, "outside"},
                      FaultCase{CorruptedProblem::Fault::kHessianUpperTriangle, "above the diagonal"},
                      FaultCase{CorruptedProblem::Fault::kNanStart, "x[1]"}));

TEST(InvalidInput, BadSettingsAreRejected) {
  SolverSettings s;
  s.tolerance = -1.0;
  std::string error;
  EXPECT_FALSE(s.validate(&error));
  EXPECT_NE(error.find("tolerance"), std::string::npos);
  auto p = find_test_problem("HS071")->make();
  InteriorPointSolver solver(s);
  const auto r = solver.solve(*p);
  EXPECT_EQ(r.status, SolverStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("tolerance"), std::string::npos);
}

TEST(InvalidInput, WarmStartOfWrongSizeIsRejected) {
  auto p = find_test_problem("HS071")->make();
  InteriorPointSolver solver(SolverSettings::strict());
  auto r = solver.solve(*p);
  ASSERT_EQ(r.status, SolverStatus::kSolved);
  solver::PrimalDualPoint warm = r.solution;
  warm.slacks.resize(5);
  const auto bad = solver.solve(*p, &warm);
  EXPECT_EQ(bad.status, SolverStatus::kInvalidProblem);
  EXPECT_NE(bad.message.find("slacks"), std::string::npos) << bad.message;
}

TEST(Limits, MaxIterationsAndTimeLimitAreReported) {
  auto p = find_test_problem("HS100")->make();
  SolverSettings s = SolverSettings::strict();
  s.max_iterations = 2;
  InteriorPointSolver solver(s);
  const auto r = solver.solve(*p);
  EXPECT_EQ(r.status, SolverStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  s.max_iterations = 3000;
  s.max_wall_time_s = 1e-9;
  solver.set_settings(s);
  EXPECT_EQ(solver.solve(*p).status, SolverStatus::kTimeLimit);
}

class WarmStart : public ::testing::TestWithParam<const char*> {};

TEST_P(WarmStart, FromItsOwnSolutionConvergesInAtMostThreeIterations) {
  auto p = find_test_problem(GetParam())->make();
  InteriorPointSolver solver(SolverSettings::strict());
  const auto cold = solver.solve(*p);
  ASSERT_EQ(cold.status, SolverStatus::kSolved) << cold.brief_report();
  const auto warm = solver.solve(*p, &cold.solution);
  EXPECT_EQ(warm.status, SolverStatus::kSolved) << warm.brief_report();
  EXPECT_LE(warm.iterations, 3);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-8 * std::max(1.0, std::abs(cold.objective)));
  EXPECT_TRUE(warm.reused_symbolic);
}

INSTANTIATE_TEST_SUITE_P(Problems, WarmStart,
                         ::testing::Values("HS014", "HS035", "HS071", "HS076", "HS100", "HS118"));

TEST(Determinism, SameInputGivesBitIdenticalOutput) {
  for (const char* name : {"HS071", "HS100", "HS118"}) {
    auto p1 = find_test_problem(name)->make();
    auto p2 = find_test_problem(name)->make();
    const auto a = solve_strict(*p1);
    const auto b = solve_strict(*p2);
    ASSERT_EQ(a.iterations, b.iterations) << name;
    ASSERT_EQ(a.solution.x.size(), b.solution.x.size());
    EXPECT_EQ(std::memcmp(a.solution.x.data(), b.solution.x.data(),
                          sizeof(double) * static_cast<size_t>(a.solution.x.size())), 0) << name;
    EXPECT_EQ(std::memcmp(&a.objective, &b.objective, sizeof(double)), 0) << name;
  }
}

TEST(Presets, PaperPresetStopsAtItsLooseTolerance) {
  const SolverSettings paper = SolverSettings::paper();
  EXPECT_EQ(paper.max_iterations, 100);
  EXPECT_DOUBLE_EQ(paper.tolerance, 0.01);
  auto p = find_test_problem("HS071")->make();
  InteriorPointSolver solver(paper);
  const auto r = solver.solve(*p);
  EXPECT_TRUE(solver::succeeded(r.status)) << r.brief_report();
  EXPECT_LE(r.kkt_error, 0.01);
  EXPECT_NEAR(r.objective, 17.0140173, 0.1);
}

class PaperMerit : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperMerit, ResidualNormMeritSolvesConvexProblems) {
  const TestProblem* tp = find_test_problem(GetParam());
  auto p = tp->make();
  SolverSettings s = SolverSettings::strict();
  s.merit = solver::MeritFunction::kResidualNormSquared;
  InteriorPointSolver solver(s);
  const auto r = solver.solve(*p);
  EXPECT_TRUE(solver::succeeded(r.status)) << r.brief_report();
  EXPECT_NEAR(r.objective, tp->known_optimum, 1e-6 * std::max(1.0, std::abs(tp->known_optimum)));
}

INSTANTIATE_TEST_SUITE_P(Problems, PaperMerit,
                         ::testing::Values("HS021", "HS035", "HS051", "HS053", "HS076", "HS118"));

TEST(Report, BriefReportNamesStatusAndIterations) {
  auto p = find_test_problem("HS071")->make();
  const auto r = solve_strict(*p);
  const std::string line = r.brief_report();
  EXPECT_NE(line.find("solved"), std::string::npos) << line;
  EXPECT_NE(line.find(std::to_string(r.iterations) + " it"), std::string::npos) << line;
  EXPECT_GT(r.timings.total_s, 0.0);
  EXPECT_GT(r.factorizations, 0);
}

}  // namespace
}  // namespace formation::testing
