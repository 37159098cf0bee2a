// The finite-difference checker finds wrong and missing derivatives.

#include "formation/solver/derivative_checker.h"

#include <gtest/gtest.h>

#include "problems/hs_problems.h"

namespace formation::testing {
namespace {

// HS071 with one wrong gradient entry or one Hessian entry dropped.
class BrokenDerivatives final : public solver::NlpProblem {
 public:
  enum class Break { kGradient, kHessianMissing, kJacobian };
  explicit BrokenDerivatives(Break b) : break_(b), base_(find_test_problem("HS071")->make()) {}
  solver::ProblemDimensions dimensions() const override { return base_->dimensions(); }
  void initial_point(Eigen::Ref<Eigen::VectorXd> x) const override { base_->initial_point(x); }
  solver::SparsityPattern equality_jacobian_pattern() const override { return base_->equality_jacobian_pattern(); }
  solver::SparsityPattern inequality_jacobian_pattern() const override { return base_->inequality_jacobian_pattern(); }
  solver::SparsityPattern hessian_pattern() const override {
    auto p = base_->hessian_pattern();
    if (break_ == Break::kHessianMissing) {
      p.rows.pop_back();
      p.cols.pop_back();
    }
    return p;
  }
  bool objective(const Eigen::VectorXd& x, double& v) override { return base_->objective(x, v); }
  bool gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) override {
    const bool ok = base_->gradient(x, g);
    if (break_ == Break::kGradient) g[2] *= 1.01;
    return ok;
  }
  bool equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) override { return base_->equalities(x, h); }
  bool inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) override { return base_->inequalities(x, g); }
  bool equality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override {
    const bool ok = base_->equality_jacobian(x, v);
    if (break_ == Break::kJacobian) v[0] += 0.5;
    return ok;
  }
  bool inequality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override { return base_->inequality_jacobian(x, v); }
  bool hessian(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& w, const Eigen::VectorXd& l,
               Eigen::Ref<Eigen::VectorXd> v) override {
    Eigen::VectorXd full(base_->hessian_pattern().nonzeros());
    const bool ok = base_->hessian(x, s, w, l, full);
    v = full.head(v.size());
    return ok;
  }

 private:
  Break break_;
  std::unique_ptr<solver::NlpProblem> base_;
};

Eigen::VectorXd point() { return Eigen::Vector4d(1.3, 4.2, 3.7, 1.9); }

TEST(DerivativeChecker, AcceptsCorrectDerivatives) {
  auto p = find_test_problem("HS071")->make();
  const auto report = solver::check_derivatives(*p, point());
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_LT(report.max_relative_error, 1e-6);
}

TEST(DerivativeChecker, FindsWrongGradient) {
  BrokenDerivatives p(BrokenDerivatives::Break::kGradient);
  const auto report = solver::check_derivatives(p, point());
  ASSERT_FALSE(report.ok);
  EXPECT_EQ(report.mismatches.front().what, "gradient");
  EXPECT_EQ(report.mismatches.front().col, 2);
}

TEST(DerivativeChecker, FindsWrongJacobian) {
  BrokenDerivatives p(BrokenDerivatives::Break::kJacobian);
  const auto report = solver::check_derivatives(p, point());
  ASSERT_FALSE(report.ok);
  EXPECT_EQ(report.mismatches.front().what, "equality_jacobian");
}

TEST(DerivativeChecker, FindsHessianEntryMissingFromPattern) {
  BrokenDerivatives p(BrokenDerivatives::Break::kHessianMissing);
  const auto report = solver::check_derivatives(p, point());
  ASSERT_FALSE(report.ok);
  EXPECT_EQ(report.mismatches.front().what, "hessian");
}

TEST(DerivativeChecker, WrongSizeIsAnError) {
  auto p = find_test_problem("HS071")->make();
  const auto report = solver::check_derivatives(*p, Eigen::VectorXd::Zero(3));
  EXPECT_FALSE(report.ok);
  EXPECT_FALSE(report.error.empty());
}

}  // namespace
}  // namespace formation::testing
