#include "formation/solver/settings.h"

#include <cmath>
#include <sstream>

namespace formation::solver {
namespace {

bool fail(std::string* error, const char* field, double value, const char* expected) {
  if (error) {
    std::ostringstream os;
    os << "solver setting " << field << " = " << value << " is invalid: expected " << expected;
    *error = os.str();
  }
  return false;
}

}  // namespace

bool SolverSettings::validate(std::string* error) const {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (max_iterations < 0) return fail(error, "max_iterations", max_iterations, ">= 0");
  if (!finite_positive(tolerance)) return fail(error, "tolerance", tolerance, "> 0");
  if (!finite_positive(acceptable_tolerance) || acceptable_tolerance < tolerance)
    return fail(error, "acceptable_tolerance", acceptable_tolerance, ">= tolerance");
  if (acceptable_iterations < 1)
    return fail(error, "acceptable_iterations", acceptable_iterations, ">= 1");
  if (!(max_wall_time_s >= 0.0) || std::isinf(max_wall_time_s))
    return fail(error, "max_wall_time_s", max_wall_time_s, ">= 0 (0 disables)");
  if (!finite_positive(diverging_iterate_norm))
    return fail(error, "diverging_iterate_norm", diverging_iterate_norm, "> 0");
  if (!finite_positive(mu_initial)) return fail(error, "mu_initial", mu_initial, "> 0");
  if (!(mu_decrease_factor > 0.0 && mu_decrease_factor < 1.0))
    return fail(error, "mu_decrease_factor", mu_decrease_factor, "in (0, 1)");
  if (!(mu_superlinear_power > 1.0 && mu_superlinear_power < 2.0))
    return fail(error, "mu_superlinear_power", mu_superlinear_power, "in (1, 2)");
  if (!finite_positive(barrier_tolerance_factor))
    return fail(error, "barrier_tolerance_factor", barrier_tolerance_factor, "> 0");
  if (!(fraction_to_boundary_min > 0.0 && fraction_to_boundary_min < 1.0))
    return fail(error, "fraction_to_boundary_min", fraction_to_boundary_min, "in (0, 1)");
  if (!(armijo_factor > 0.0 && armijo_factor < 0.5))
    return fail(error, "armijo_factor", armijo_factor, "in (0, 0.5)");
  if (!(backtrack_factor > 0.0 && backtrack_factor < 1.0))
    return fail(error, "backtrack_factor", backtrack_factor, "in (0, 1)");
  if (max_backtracks < 1) return fail(error, "max_backtracks", max_backtracks, ">= 1");
  if (!(dual_regularization >= 0.0 && dual_regularization < 1.0))
    return fail(error, "dual_regularization", dual_regularization, "in [0, 1)");
  if (!(primal_regularization_static >= 0.0 && primal_regularization_static < 1.0))
    return fail(error, "primal_regularization_static", primal_regularization_static, "in [0, 1)");
  if (!finite_positive(primal_regularization_first))
    return fail(error, "primal_regularization_first", primal_regularization_first, "> 0");
  if (!(primal_regularization_max >= primal_regularization_first))
    return fail(error, "primal_regularization_max", primal_regularization_max,
                ">= primal_regularization_first");
  if (iterative_refinement_steps < 0)
    return fail(error, "iterative_refinement_steps", iterative_refinement_steps, ">= 0");
  if (!(bound_push > 0.0 && bound_push < 0.5))
    return fail(error, "bound_push", bound_push, "in (0, 0.5)");
  if (!(warm_start_push > 0.0 && warm_start_push < 0.5))
    return fail(error, "warm_start_push", warm_start_push, "in (0, 0.5)");
  return true;
}

SolverSettings SolverSettings::paper() {
  SolverSettings s;
  s.max_iterations = 100;  // C = 100 (§5)
  s.tolerance = 0.01;      // ξ = 0.01 (§5)
  s.acceptable_tolerance = 0.01;
  return s;
}

SolverSettings SolverSettings::strict() {
  SolverSettings s;
  s.tolerance = 1e-8;
  s.acceptable_tolerance = 1e-6;
  return s;
}

const char* to_string(BarrierStrategy strategy) {
  switch (strategy) {
    case BarrierStrategy::kMonotone: return "monotone";
    case BarrierStrategy::kMehrotra: return "mehrotra";
  }
  return "unknown";
}

const char* to_string(MeritFunction merit) {
  switch (merit) {
    case MeritFunction::kFilter: return "filter";
    case MeritFunction::kL1Penalty: return "l1-penalty";
    case MeritFunction::kResidualNormSquared: return "residual-norm-squared";
  }
  return "unknown";
}

}  // namespace formation::solver
