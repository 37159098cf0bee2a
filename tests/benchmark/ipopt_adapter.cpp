#include "ipopt_adapter.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>

namespace formation::benchmark {
namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr double kIpoptInfinity = 2e19;  // beyond Ipopt's ±1e19 "no bound"

class ProblemTnlp final : public Ipopt::TNLP {
 public:
  ProblemTnlp(solver::NlpProblem& p, const solver::PrimalDualPoint* warm)
      : p_(p), warm_(warm), dims_(p.dimensions()), jac_eq_(p.equality_jacobian_pattern()),
        jac_in_(p.inequality_jacobian_pattern()), hess_(p.hessian_pattern()),
        x_(dims_.num_variables), w_(dims_.num_equalities), lam_(dims_.num_inequalities) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = dims_.num_variables;
    m = dims_.num_equalities + dims_.num_inequalities;
    nnz_jac = jac_eq_.nonzeros() + jac_in_.nonzeros();
    nnz_h = hess_.nonzeros();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    Eigen::VectorXd l(n), u(n);
    p_.variable_bounds(l, u);
    for (Index i = 0; i < n; ++i) {
      xl[i] = std::isfinite(l[i]) ? l[i] : -kIpoptInfinity;
      xu[i] = std::isfinite(u[i]) ? u[i] : kIpoptInfinity;
    }
    for (Index i = 0; i < m; ++i) {
      gl[i] = i < dims_.num_equalities ? 0.0 : -kIpoptInfinity;
      gu[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl, Number* zu,
                          Index m, bool init_lambda, Number* lambda) override {
    Eigen::Map<Eigen::VectorXd> xm(x, n);
    if (init_x) {
      if (warm_) xm = warm_->x; else p_.initial_point(xm);
    }
    if (init_z && warm_) {
      Eigen::Map<Eigen::VectorXd>(zl, n) = warm_->lower_bound_multipliers;
      Eigen::Map<Eigen::VectorXd>(zu, n) = warm_->upper_bound_multipliers;
    }
    if (init_lambda && warm_) {
      Eigen::Map<Eigen::VectorXd> lm(lambda, m);
      lm.head(dims_.num_equalities) = warm_->eq_multipliers;
      lm.tail(dims_.num_inequalities) = warm_->ineq_multipliers;
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    load(n, x);
    return p_.objective(x_, f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    load(n, x);
    Eigen::Map<Eigen::VectorXd> gm(g, n);
    return p_.gradient(x_, gm);
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    load(n, x);
    Eigen::Map<Eigen::VectorXd> gm(g, m);
    return (dims_.num_equalities == 0 || p_.equalities(x_, gm.head(dims_.num_equalities))) &&
           (dims_.num_inequalities == 0 || p_.inequalities(x_, gm.tail(dims_.num_inequalities)));
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    const int ne = jac_eq_.nonzeros();
    if (values == nullptr) {
      for (int k = 0; k < ne; ++k) {
        rows[k] = jac_eq_.rows[k];
        cols[k] = jac_eq_.cols[k];
      }
      for (int k = 0; k < jac_in_.nonzeros(); ++k) {
        rows[ne + k] = dims_.num_equalities + jac_in_.rows[k];
        cols[ne + k] = jac_in_.cols[k];
      }
      return true;
    }
    load(n, x);
    Eigen::Map<Eigen::VectorXd> v(values, nele);
    return (ne == 0 || p_.equality_jacobian(x_, v.head(ne))) &&
           (jac_in_.nonzeros() == 0 || p_.inequality_jacobian(x_, v.tail(jac_in_.nonzeros())));
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      for (int k = 0; k < hess_.nonzeros(); ++k) {
        rows[k] = hess_.rows[k];
        cols[k] = hess_.cols[k];
      }
      return true;
    }
    load(n, x);
    for (int i = 0; i < dims_.num_equalities; ++i) w_[i] = lambda[i];
    for (int i = 0; i < dims_.num_inequalities; ++i) lam_[i] = lambda[dims_.num_equalities + i];
    Eigen::Map<Eigen::VectorXd> v(values, nele);
    return p_.hessian(x_, obj_factor, w_, lam_, v);
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    objective_ = obj;
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  double objective_ = 0.0;
  Eigen::VectorXd solution_;

 private:
  void load(Index n, const Number* x) { x_ = Eigen::Map<const Eigen::VectorXd>(x, n); }
  solver::NlpProblem& p_;
  const solver::PrimalDualPoint* warm_;
  solver::ProblemDimensions dims_;
  solver::SparsityPattern jac_eq_, jac_in_, hess_;
  Eigen::VectorXd x_, w_, lam_;
};

}  // namespace

struct IpoptRunner::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptRunner::IpoptRunner(double tolerance) : impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  auto& o = *impl_->app->Options();
  o.SetNumericValue("tol", tolerance);
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("linear_solver", "mumps");
  impl_->app->Initialize();
}

IpoptRunner::~IpoptRunner() = default;

IpoptOutcome IpoptRunner::solve(solver::NlpProblem& problem, const solver::PrimalDualPoint* warm) {
  auto& o = *impl_->app->Options();
  o.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  Ipopt::SmartPtr<ProblemTnlp> tnlp = new ProblemTnlp(problem, warm);
  const auto start = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = impl_->app->OptimizeTNLP(tnlp);
  IpoptOutcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.status = out.solved ? (status == Ipopt::Solve_Succeeded ? "solved" : "acceptable")
                          : "ipopt_status_" + std::to_string(static_cast<int>(status));
  out.objective = tnlp->objective_;
  out.x = tnlp->solution_;
  if (auto stats = impl_->app->Statistics(); Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();
  return out;
}

}  // namespace formation::benchmark
