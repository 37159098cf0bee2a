#pragma once
// The nonlinear program the interior-point solver accepts:
//
//   min f(x)   s.t.   h(x) = 0,   g(x) <= 0,   x_l <= x <= x_u
//
// with infinite bounds allowed. The caller supplies values and derivatives;
// sparsity patterns are declared once and values are delivered in pattern
// order. Evaluation callbacks return false when they cannot evaluate at x
// (the solver then shortens the step or stops with a clear status).

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace formation::solver {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Coordinate (triplet) sparsity pattern. Duplicate entries are allowed and
// summed. For the Hessian only the lower triangle (row >= col) is given.
struct SparsityPattern {
  std::vector<int> rows;
  std::vector<int> cols;

  int nonzeros() const { return static_cast<int>(rows.size()); }
  void add(int row, int col) {
    rows.push_back(row);
    cols.push_back(col);
  }
  bool operator==(const SparsityPattern&) const = default;
};

struct ProblemDimensions {
  int num_variables = 0;
  int num_equalities = 0;
  int num_inequalities = 0;
};

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;

  virtual ProblemDimensions dimensions() const = 0;

  // Defaults to free variables.
  virtual void variable_bounds(Eigen::Ref<Eigen::VectorXd> lower,
                               Eigen::Ref<Eigen::VectorXd> upper) const {
    lower.setConstant(-kInfinity);
    upper.setConstant(kInfinity);
  }

  virtual void initial_point(Eigen::Ref<Eigen::VectorXd> x) const = 0;

  virtual SparsityPattern equality_jacobian_pattern() const = 0;
  virtual SparsityPattern inequality_jacobian_pattern() const = 0;
  // Lower triangle of the Hessian of the Lagrangian.
  virtual SparsityPattern hessian_pattern() const = 0;

  virtual bool objective(const Eigen::VectorXd& x, double& value) = 0;
  virtual bool gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad) = 0;
  virtual bool equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) = 0;
  // g(x) <= 0 convention.
  virtual bool inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) = 0;
  virtual bool equality_jacobian(const Eigen::VectorXd& x,
                                 Eigen::Ref<Eigen::VectorXd> values) = 0;
  virtual bool inequality_jacobian(const Eigen::VectorXd& x,
                                   Eigen::Ref<Eigen::VectorXd> values) = 0;
  // Values of  objective_factor * ∇²f + Σ y_eq,i ∇²h_i + Σ y_ineq,j ∇²g_j
  // in hessian_pattern() order.
  virtual bool hessian(const Eigen::VectorXd& x, double objective_factor,
                       const Eigen::VectorXd& eq_multipliers,
                       const Eigen::VectorXd& ineq_multipliers,
                       Eigen::Ref<Eigen::VectorXd> values) = 0;
};

}  // namespace formation::solver
