#pragma once
// Solver settings: one documented field per knob, validated before a solve.

#include <string>

namespace formation::solver {

// How the barrier parameter μ is driven to zero (§4.2 Step 2 "choose μ_k").
enum class BarrierStrategy {
  kMonotone,  // Fiacco–McCormick: fix μ until the barrier problem is solved
              // to κ_ε·μ, then μ ← max(tol/10, min(κ_μ μ, μ^θ_μ)). Ipopt's default.
  kMehrotra,  // Adaptive: affine-scaling predictor, σ = (μ_aff/μ)^3, and a
              // second-order corrector. Falls back to monotone if a step fails.
};

// The multipliers of a cold start (§4.2 Step 0 asks only (λ, s) > 0).
enum class ColdMultipliers {
  kCentralPath,  // s λ = μ₀ for each inequality row and bound, capped at 1: a
                 // row far from binding starts near 0, its curvature out of
                 // the Hessian of the Lagrangian. The default.
  kUnit,         // λ = z = 1 on every row and bound.
};

// Merit function for the backtracking line search (§4.2 Step 5).
enum class MeritFunction {
  kFilter,             // Ipopt's filter on (θ, φ) with second-order correction; default.
  kL1Penalty,          // barrier objective + ν(‖h‖₁ + ‖g+s‖₁).
  kResidualNormSquared,  // the paper's φ(v) = ‖F_μ(v)‖²₂, with its step rule.
};

struct SolverSettings {
  // --- termination --------------------------------------------------------
  int max_iterations = 3000;          // C in the paper.
  double tolerance = 1e-8;            // ξ: scaled KKT error to declare "solved".
  double acceptable_tolerance = 1e-6;  // "acceptable" if held for acceptable_iterations.
  int acceptable_iterations = 15;
  double max_wall_time_s = 0.0;       // 0 disables the time limit.
  double diverging_iterate_norm = 1e20;  // ‖x‖∞ beyond this: "diverging".

  // --- barrier ------------------------------------------------------------
  BarrierStrategy barrier = BarrierStrategy::kMonotone;
  double mu_initial = 0.1;
  double mu_decrease_factor = 0.2;    // κ_μ
  double mu_superlinear_power = 1.5;  // θ_μ
  double barrier_tolerance_factor = 10.0;  // κ_ε
  double fraction_to_boundary_min = 0.99;  // τ_min; τ = max(τ_min, 1 − μ)

  // --- line search --------------------------------------------------------
  MeritFunction merit = MeritFunction::kFilter;
  double armijo_factor = 1e-4;        // β in Step 5
  double backtrack_factor = 0.5;
  int max_backtracks = 40;
  bool second_order_correction = true;
  // Once an iterate satisfies every inequality strictly, keep it so: slacks
  // are reset to s = −g(x) and trial points with g_i(x) >= 0 are rejected
  // (KNITRO's "feasible mode"). A plan cut short by an iteration or time
  // limit is then still safe, and degenerate optima are approached from the
  // inside. Used with the filter and the ℓ1 merit.
  bool stay_feasible = true;

  // --- linear algebra -----------------------------------------------------
  // Static regularization that makes the KKT matrix quasi-definite, so an
  // LDLᵀ without pivoting never meets an exact zero pivot: δ_c on the
  // constraint block (refined away), ε_w on the primal block (kept in the
  // step as a tiny proximal term).
  double dual_regularization = 1e-8;
  double primal_regularization_static = 0.0;  // off by default: see docs/solver.md
  double primal_regularization_first = 1e-4;  // first δ_w tried on wrong inertia
  double primal_regularization_max = 1e40;
  int iterative_refinement_steps = 5;

  // --- starting point -----------------------------------------------------
  double bound_push = 1e-2;           // κ₁: relative push of x0 and s0 into the interior
  double warm_start_push = 1e-8;      // push applied to a warm start (keeps it close)
  ColdMultipliers cold_multipliers = ColdMultipliers::kCentralPath;

  // --- output -------------------------------------------------------------
  int print_level = 0;  // 0 silent, 1 one line per iteration on stderr

  // Returns true when every field is in range; otherwise fills *error with
  // the first offending field and its value.
  bool validate(std::string* error) const;

  // The paper's settings (§5): C = 100 iterations, ξ = 0.01.
  static SolverSettings paper();
  // Tight tolerances for verification: ξ = 1e-8.
  static SolverSettings strict();
};

const char* to_string(BarrierStrategy strategy);
const char* to_string(MeritFunction merit);

}  // namespace formation::solver
