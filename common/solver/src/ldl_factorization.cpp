#include "ldl_factorization.h"

#include <amd.h>
// ldl.h has no extern "C" guard of its own.
extern "C" {
#include <ldl.h>
}

#include <cmath>

namespace formation::solver {

bool LdlFactorization::analyze(int n, const std::vector<int>& col_starts,
                               const std::vector<int>& row_indices, std::string* error) {
  n_ = n;
  ap_ = col_starts;
  ai_ = row_indices;
  perm_.assign(static_cast<size_t>(n), 0);
  perm_inv_.assign(static_cast<size_t>(n), 0);
  if (n == 0) return true;

  double control[AMD_CONTROL];
  double info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(n, ap_.data(), ai_.data(), perm_.data(), control, info);
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) {
    if (error) *error = "AMD ordering failed with status " + std::to_string(status);
    return false;
  }

  lp_.assign(static_cast<size_t>(n) + 1, 0);
  parent_.assign(static_cast<size_t>(n), 0);
  lnz_.assign(static_cast<size_t>(n), 0);
  flag_.assign(static_cast<size_t>(n), 0);
  ldl_symbolic(n, ap_.data(), ai_.data(), lp_.data(), parent_.data(), lnz_.data(),
               flag_.data(), perm_.data(), perm_inv_.data());
  const size_t lnz = static_cast<size_t>(lp_[static_cast<size_t>(n)]);
  li_.assign(std::max<size_t>(lnz, 1), 0);
  lx_.assign(std::max<size_t>(lnz, 1), 0.0);
  d_.assign(static_cast<size_t>(n), 0.0);
  y_.assign(static_cast<size_t>(n), 0.0);
  pattern_.assign(static_cast<size_t>(n), 0);
  work_.assign(static_cast<size_t>(n), 0.0);
  return true;
}

bool LdlFactorization::factorize(const std::vector<double>& values, Inertia* inertia) {
  *inertia = Inertia{};
  if (n_ == 0) return true;
  // ldl_numeric takes non-const pointers but does not modify the matrix.
  auto* ax = const_cast<double*>(values.data());
  const int done = ldl_numeric(n_, ap_.data(), ai_.data(), ax, lp_.data(), parent_.data(),
                               lnz_.data(), li_.data(), lx_.data(), d_.data(), y_.data(),
                               pattern_.data(), flag_.data(), perm_.data(), perm_inv_.data());
  for (int k = 0; k < done; ++k) {
    const double dk = d_[static_cast<size_t>(k)];
    if (!std::isfinite(dk)) {
      inertia->zero += 1;
    } else if (dk > 0.0) {
      inertia->positive += 1;
    } else {
      inertia->negative += 1;
    }
  }
  if (done < n_) {
    inertia->zero += n_ - done;
    return false;
  }
  return inertia->zero == 0;
}

void LdlFactorization::solve(Eigen::Ref<Eigen::VectorXd> rhs) {
  if (n_ == 0) return;
  double* b = rhs.data();
  // x = P' L'^{-1} D^{-1} L^{-1} P b
  ldl_perm(n_, work_.data(), b, perm_.data());
  ldl_lsolve(n_, work_.data(), lp_.data(), li_.data(), lx_.data());
  ldl_dsolve(n_, work_.data(), d_.data());
  ldl_ltsolve(n_, work_.data(), lp_.data(), li_.data(), lx_.data());
  ldl_permt(n_, b, work_.data(), perm_.data());
}

}  // namespace formation::solver
