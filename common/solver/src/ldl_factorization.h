#pragma once
// Sparse LDL^T of a symmetric matrix with SuiteSparse's LDL and an AMD
// fill-reducing ordering. No pivoting: meant for quasi-definite KKT matrices,
// whose factorization exists for any symmetric ordering. The inertia is read
// off the diagonal D (Sylvester's law of inertia).
//
// analyze() does the ordering and symbolic factorization once per pattern;
// factorize() is called every iteration with new values.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace formation::solver {

struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;
};

class LdlFactorization {
 public:
  // The full symmetric pattern (both triangles) in compressed-column form.
  // LDL needs both triangles because which entries lie "above" the diagonal
  // depends on the AMD permutation.
  bool analyze(int n, const std::vector<int>& col_starts, const std::vector<int>& row_indices,
               std::string* error);

  // Numeric factorization of `values` (in the analyzed pattern's order).
  // Returns false when a pivot is exactly zero; *inertia is filled either way
  // (a zero pivot counts as zero and the rest of D as unknown).
  bool factorize(const std::vector<double>& values, Inertia* inertia);

  // Solves A x = b in place using the last successful factorization.
  void solve(Eigen::Ref<Eigen::VectorXd> rhs);

  int dimension() const { return n_; }

 private:
  int n_ = 0;
  std::vector<int> ap_, ai_;
  std::vector<int> lp_, parent_, lnz_, flag_, perm_, perm_inv_, li_, pattern_;
  std::vector<double> lx_, d_, y_, work_;
};

}  // namespace formation::solver
