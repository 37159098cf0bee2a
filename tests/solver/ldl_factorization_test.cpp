// The LDL^T back end on its own: inertia and solution of quasi-definite
// matrices against a dense reference.

#include "ldl_factorization.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace formation::solver {
namespace {

void to_csc(const Eigen::MatrixXd& dense, std::vector<int>& p, std::vector<int>& i,
            std::vector<double>& x) {
  Eigen::SparseMatrix<double> s = dense.sparseView();
  s.makeCompressed();
  p.assign(s.outerIndexPtr(), s.outerIndexPtr() + s.cols() + 1);
  i.assign(s.innerIndexPtr(), s.innerIndexPtr() + s.nonZeros());
  x.assign(s.valuePtr(), s.valuePtr() + s.nonZeros());
}

TEST(LdlFactorization, QuasiDefiniteInertiaAndSolve) {
  // [H Jᵀ; J −D] with H positive definite: inertia (3, 2, 0).
  Eigen::MatrixXd k(5, 5);
  k << 4, 1, 0, 1, 2,
       1, 3, 0, 0, 1,
       0, 0, 2, 1, 0,
       1, 0, 1, -1e-3, 0,
       2, 1, 0, 0, -0.5;
  std::vector<int> p, i;
  std::vector<double> x;
  to_csc(k, p, i, x);
  LdlFactorization ldl;
  std::string error;
  ASSERT_TRUE(ldl.analyze(5, p, i, &error)) << error;
  Inertia inertia;
  ASSERT_TRUE(ldl.factorize(x, &inertia));
  EXPECT_EQ(inertia.positive, 3);
  EXPECT_EQ(inertia.negative, 2);
  EXPECT_EQ(inertia.zero, 0);
  Eigen::VectorXd b(5);
  b << 1, -2, 3, 0.5, -1;
  Eigen::VectorXd sol = b;
  ldl.solve(sol);
  const Eigen::VectorXd ref = k.fullPivLu().solve(b);
  EXPECT_LT((sol - ref).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(LdlFactorization, IndefinitePrimalBlockShowsWrongInertia) {
  // H indefinite: one more negative eigenvalue than constraints.
  Eigen::MatrixXd k(3, 3);
  k << 1, 0, 1,
       0, -2, 1,
       1, 1, -1e-8;
  std::vector<int> p, i;
  std::vector<double> x;
  to_csc(k, p, i, x);
  LdlFactorization ldl;
  std::string error;
  ASSERT_TRUE(ldl.analyze(3, p, i, &error));
  Inertia inertia;
  ldl.factorize(x, &inertia);
  EXPECT_EQ(inertia.positive, 1);
  EXPECT_EQ(inertia.negative, 2);
}

TEST(LdlFactorization, ExactZeroPivotIsReported) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2, 2);
  k(0, 0) = 1.0;
  k(1, 0) = k(0, 1) = 1.0;
  k(1, 1) = 1.0;  // singular: rank 1
  std::vector<int> p, i;
  std::vector<double> x;
  to_csc(k, p, i, x);
  LdlFactorization ldl;
  std::string error;
  ASSERT_TRUE(ldl.analyze(2, p, i, &error));
  Inertia inertia;
  EXPECT_FALSE(ldl.factorize(x, &inertia));
  EXPECT_GE(inertia.zero, 1);
}

}  // namespace
}  // namespace formation::solver
