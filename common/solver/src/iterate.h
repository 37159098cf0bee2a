#pragma once
// The primal-dual point v = (x, s, w, λ, z_l, z_u) of Algorithm 1 and a
// Newton direction Δv. z_l and z_u are stored compactly, one entry per
// finite bound (ProblemData::lower_index / upper_index).

#include <Eigen/Core>
#include <vector>

namespace formation::solver {

struct Iterate {
  Eigen::VectorXd x;       // primal variables
  Eigen::VectorXd s;       // slacks: g(x) + s = 0, s > 0
  Eigen::VectorXd w;       // multipliers of h(x) = 0
  Eigen::VectorXd lambda;  // multipliers of g(x) + s = 0, λ > 0
  Eigen::VectorXd zl;      // multipliers of x >= x_l (finite bounds only)
  Eigen::VectorXd zu;      // multipliers of x <= x_u (finite bounds only)
};

struct Direction {
  Eigen::VectorXd dx, ds, dw, dlambda, dzl, dzu;
};

// Distances to the finite bounds: x_i - x_l,i and x_u,i - x_i.
inline void bound_slacks(const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const std::vector<int>& lower_index,
                         const std::vector<int>& upper_index, Eigen::VectorXd& sl,
                         Eigen::VectorXd& su) {
  sl.resize(static_cast<Eigen::Index>(lower_index.size()));
  su.resize(static_cast<Eigen::Index>(upper_index.size()));
  for (size_t k = 0; k < lower_index.size(); ++k) {
    sl[static_cast<Eigen::Index>(k)] = x[lower_index[k]] - lower[lower_index[k]];
  }
  for (size_t k = 0; k < upper_index.size(); ++k) {
    su[static_cast<Eigen::Index>(k)] = upper[upper_index[k]] - x[upper_index[k]];
  }
}

}  // namespace formation::solver
