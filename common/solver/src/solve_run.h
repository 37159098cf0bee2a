#pragma once
// One solve of the interior-point method (Algorithm 1 of the seed paper,
// §4.2): the state of a run and its steps, each defined in the file named
// beside it. Private to the solver; interior_point_solver.cpp drives it.
//
//   Step 0  initial point with (λ, s) > 0      initialization.cpp
//   Step 1  convergence and infeasibility      termination.cpp
//   Step 2  barrier parameter μ                newton_step.cpp (monotone; Mehrotra in compute_step)
//   Step 3  Newton direction, reduced KKT      newton_step.cpp (kkt_system.h)
//   Step 4  fraction-to-boundary step limits   newton_step.cpp (step_length.h)
//   Step 5  line search on a merit function    line_search_filter.cpp (the default),
//                                              line_search_l1.cpp, line_search_paper.cpp;
//                                              the pieces they share in line_search.cpp
//   Step 6  v ← v + Λ Δv                       line_search.cpp (accept)

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/solver/result.h"
#include "formation/solver/settings.h"
#include "iterate.h"
#include "kkt_system.h"
#include "problem_data.h"

namespace formation::solver::internal {

constexpr double kMultiplierSafeguard = 1e10;  // κ_Σ: keeps z_i s_i within [μ/κ_Σ, κ_Σ μ]
constexpr double kScaleMax = 100.0;            // s_max of the scaled KKT error
constexpr double kPenaltyRho = 0.1;            // ρ of the ℓ1 penalty update
constexpr int kInfeasibleStreak = 5;
constexpr int kMaxConsecutiveLineSearchFailures = 5;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// θ = ‖h‖₁ + ‖g + s‖₁: the constraint violation the filter and the ℓ1
// merit measure (at the iterate or at a trial point).
inline double theta_of(const Eigen::VectorXd& h, const Eigen::VectorXd& g, const Eigen::VectorXd& s) {
  return h.lpNorm<1>() + (g + s).lpNorm<1>();
}

inline double log_sum(const Eigen::VectorXd& v) { return v.array().log().sum(); }

// How the initial point came out (Step 0): ready, or why not. An invalid
// start (a warm start of the wrong size, a NaN in it) is the caller's
// mistake, kInvalidProblem; a failed evaluation is the problem's.
enum class StartStatus { kReady, kInvalid, kEvaluationFailed };

// Why a run stops, and the result's message.
struct Stop {
  SolverStatus status;
  std::string message;
};

class SolveRun {
 public:
  SolveRun(const SolverSettings& settings, ProblemData& data, KktSystem& kkt)
      : st_(settings), data_(data), kkt_(kkt) {}

  SolverResult run(const PrimalDualPoint* warm_start, bool reused_symbolic, double symbolic_s);

 private:
  using Clock = std::chrono::steady_clock;

  StartStatus initialize(const PrimalDualPoint* warm_start, std::string* error);
  // The pieces of initialize(): the warm start's sizes, x (warm or the
  // problem's own, pushed into its bounds), and the slacks and multipliers.
  bool warm_start_sizes_match(const PrimalDualPoint& warm, std::string* error) const;
  bool initial_primal(const PrimalDualPoint* warm, double push, std::string* error);
  bool initial_duals_warm(const PrimalDualPoint& warm, double push, std::string* error);
  void initial_duals_cold();
  // Step 1: converged, acceptable, diverging, locally infeasible, or out of
  // iterations or time; none while the run goes on. `error0` gets the
  // unperturbed optimality error.
  std::optional<Stop> check_termination(Clock::time_point start, double& error0);
  void print_iteration(double error0) const;
  // Steps 4-6: the line search of the settings' merit function, its
  // fallbacks, and the update; a stop when the run cannot go on.
  std::optional<Stop> line_search_and_update();
  void push_into_bounds(Eigen::VectorXd& x, double push) const;
  void compute_dual_residual();
  double kkt_error(double mu) const;
  double complementarity_average() const;
  int complementarity_pairs() const { return mi_ + nl_ + nu_; }
  void update_barrier_monotone();
  bool compute_step(std::string* error);
  void solve_for_direction(double mu, const Eigen::VectorXd* corr_s, const Eigen::VectorXd* corr_l,
                           const Eigen::VectorXd* corr_u, const Eigen::VectorXd& eq_residual,
                           const Eigen::VectorXd& ineq_residual, Direction& out);
  // Fraction-to-boundary step limits (Step 4): primal over s and the bound
  // slacks, dual over λ, z_l, z_u.
  double max_primal_step(const Direction& d, double tau) const;
  double max_dual_step(const Direction& d, double tau) const;
  enum class LineSearchOutcome { kAccepted, kFailed };
  LineSearchOutcome line_search_l1();
  LineSearchOutcome line_search_filter();
  bool tiny_step(const Direction& d, double alpha_max, double alpha_d);
  double barrier_directional_derivative(const Direction& d) const;
  LineSearchOutcome line_search_paper();
  bool try_fallback_step();
  double barrier_value(double f, const Eigen::VectorXd& s, const Eigen::VectorXd& sl,
                       const Eigen::VectorXd& su) const;
  double residual_norm_squared(const Iterate& v, const Eigen::VectorXd& h,
                               const Eigen::VectorXd& g);
  bool evaluate_trial(const Eigen::VectorXd& x);
  void accept(const Direction& d, double alpha_p, double alpha_s, double alpha_d);
  bool infeasibility_stationary() const;
  double constraint_violation() const;  // max(‖h‖∞, ‖max(g, 0)‖∞)
  void fill_result(SolverResult& result) const;

  const SolverSettings& st_;
  ProblemData& data_;
  KktSystem& kkt_;
  int n_ = 0, me_ = 0, mi_ = 0, nl_ = 0, nu_ = 0;

  Iterate it_;
  double f_ = 0.0;
  Eigen::VectorXd h_, g_, sl_, su_, rd_;
  // Trial point of the line search.
  Eigen::VectorXd x_trial_, s_trial_, h_trial_, g_trial_, sl_trial_, su_trial_;
  double f_trial_ = 0.0;

  Direction dir_, dir_aux_;
  Eigen::VectorXd rhs_, rs_, rzl_, rzu_, work_n_, primal_diag_, ineq_diag_;
  // Filter of (θ, φ) pairs (Wächter & Biegler 2006), reset when μ changes.
  std::vector<std::pair<double, double>> filter_;
  double filter_mu_ = -1.0, theta_max_ = -1.0, theta_min_ = 0.0;
  double mu_ = 0.1, tau_ = 0.99, penalty_ = 0.0, delta_w_ = 0.0, last_delta_w_ = 0.0;
  bool mehrotra_ = false;
  bool feasible_mode_ = false;  // see SolverSettings::stay_feasible
  bool initialized_ = false;    // the iterate and its function values exist
  bool force_mu_decrease_ = false;
  int iterations_ = 0, factorizations_ = 0, inertia_corrections_ = 0;
  int acceptable_streak_ = 0, infeasible_streak_ = 0, line_search_failures_ = 0;
  double streak_violation_ = 0.0;
  double last_alpha_p_ = 0.0, last_alpha_d_ = 0.0, last_alpha_max_ = 0.0;
  SolverTimings timings_;
};

}  // namespace formation::solver::internal
