#pragma once
// The reduced Newton system of Algorithm 1 (§4.2, Step 3). Eliminating the
// slack and bound-multiplier steps from the perturbed KKT system leaves the
// symmetric quasi-definite matrix
//
//        [ H + Σ_x + δ_w I    J_hᵀ        J_gᵀ              ]
//   K =  [ J_h                −δ_c I      0                 ]
//        [ J_g                0           −(S Λ⁻¹ + δ_c I)  ]
//
// (docs/solver.md derives it). This class owns its sparsity pattern, the
// LDLᵀ factorization with inertia correction (δ_w) and iterative
// refinement against the matrix without the static dual regularization δ_c.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "formation/solver/settings.h"
#include "ldl_factorization.h"
#include "problem_data.h"

namespace formation::solver {

class KktSystem {
 public:
  // Builds the pattern for this problem and runs the symbolic analysis.
  bool setup(const ProblemData& data, std::string* error);
  // True when setup() was done for the same dimensions and patterns, so the
  // symbolic analysis can be reused.
  bool matches(const ProblemData& data) const;

  // Numeric values from the latest Hessian and Jacobians, with the given
  // diagonals: primal_diagonal = Σ_x, dual diagonals exclude δ_c (added here).
  void assemble(const ProblemData& data, const Eigen::VectorXd& primal_diagonal,
                const Eigen::VectorXd& ineq_diagonal, double primal_regularization,
                double dual_regularization);

  struct FactorOutcome {
    bool ok = false;
    double delta_w = 0.0;
    int attempts = 0;
  };
  // Factorizes, increasing δ_w (Ipopt's rule) until the inertia is
  // (n, m, 0). `last_delta_w` carries the previous iteration's δ_w. δ_w is
  // part of the step (it convexifies), so refinement keeps it.
  FactorOutcome factorize(const SolverSettings& settings, double& last_delta_w);

  // Solves K x = rhs in place with up to `refinement_steps` steps of
  // iterative refinement against K with δ_c removed.
  void solve(Eigen::VectorXd& rhs_to_solution, int refinement_steps);

  int dimension() const { return dim_; }

 private:
  void multiply_unregularized(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;

  int n_ = 0, m_eq_ = 0, m_ineq_ = 0, dim_ = 0;
  SparsityPattern hess_pattern_, jac_eq_pattern_, jac_ineq_pattern_;
  std::vector<int> col_starts_, row_indices_;
  // Position in values_ of each source entry: lower and upper (mirror) slots.
  std::vector<int> hess_lo_, hess_up_, jac_eq_lo_, jac_eq_up_, jac_ineq_lo_, jac_ineq_up_;
  std::vector<int> diag_;
  std::vector<double> base_values_;  // assembled, without δ_w
  std::vector<double> values_;       // with δ_w > 0, when a correction was needed
  bool corrected_ = false;           // the last factorization had δ_w > 0
  const std::vector<double>& factorized() const { return corrected_ ? values_ : base_values_; }
  Eigen::VectorXd removed_regularization_;  // −δ_c on dual rows, 0 on primal rows
  LdlFactorization ldl_;
  Eigen::VectorXd residual_, correction_, solution_;
  bool ready_ = false;
};

}  // namespace formation::solver
