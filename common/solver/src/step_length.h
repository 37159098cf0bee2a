#pragma once
// Step-length rules of Algorithm 1, Steps 4–5.

#include <Eigen/Core>
#include <vector>

namespace formation::solver {

// Largest α in (0, 1] with v + α dv >= (1 − τ) v for a positive vector v:
// the fraction-to-boundary rule. With τ = 1 this is the paper's
// α̂ = −1 / min(V⁻¹ Δv, −1) capped at 1 (Step 4).
inline double fraction_to_boundary(const Eigen::VectorXd& v, const Eigen::VectorXd& dv,
                                   double tau) {
  double alpha = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv[i] < 0.0) alpha = std::min(alpha, -tau * v[i] / dv[i]);
  }
  return alpha;
}

// The same for the bound slacks x − x_l (direction dx) and x_u − x (−dx).
inline double fraction_to_bounds(const Eigen::VectorXd& sl, const Eigen::VectorXd& su,
                                 const Eigen::VectorXd& dx, const std::vector<int>& lower_index,
                                 const std::vector<int>& upper_index, double tau) {
  double alpha = 1.0;
  for (size_t k = 0; k < lower_index.size(); ++k) {
    const double d = dx[lower_index[k]];
    if (d < 0.0) alpha = std::min(alpha, -tau * sl[static_cast<Eigen::Index>(k)] / d);
  }
  for (size_t k = 0; k < upper_index.size(); ++k) {
    const double d = -dx[upper_index[k]];
    if (d < 0.0) alpha = std::min(alpha, -tau * su[static_cast<Eigen::Index>(k)] / d);
  }
  return alpha;
}

}  // namespace formation::solver
