#include "formation/solver/derivative_checker.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace formation::solver {
namespace {

struct Evaluator {
  NlpProblem& p;
  ProblemDimensions d;
  bool values(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& h, Eigen::VectorXd& g) {
    h.resize(d.num_equalities);
    g.resize(d.num_inequalities);
    return p.objective(x, f) && (d.num_equalities == 0 || p.equalities(x, h)) &&
           (d.num_inequalities == 0 || p.inequalities(x, g));
  }
  // Dense gradient and Jacobians from the sparse callbacks.
  bool first(const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::MatrixXd& jh,
             Eigen::MatrixXd& jg) {
    grad.resize(d.num_variables);
    if (!p.gradient(x, grad)) return false;
    auto dense = [&](const SparsityPattern& pat, int rows, bool eq, Eigen::MatrixXd& out) {
      Eigen::VectorXd v(pat.nonzeros());
      out.setZero(rows, d.num_variables);
      if (pat.nonzeros() == 0) return true;
      if (!(eq ? p.equality_jacobian(x, v) : p.inequality_jacobian(x, v))) return false;
      for (int k = 0; k < pat.nonzeros(); ++k) out(pat.rows[k], pat.cols[k]) += v[k];
      return true;
    };
    return dense(p.equality_jacobian_pattern(), d.num_equalities, true, jh) &&
           dense(p.inequality_jacobian_pattern(), d.num_inequalities, false, jg);
  }
};

}  // namespace

std::string DerivativeCheckReport::summary() const {
  std::ostringstream os;
  if (!error.empty()) return "derivative check could not run: " + error;
  os << (ok ? "derivatives OK" : "derivative MISMATCH") << ", max relative error "
     << max_relative_error;
  for (const auto& m : mismatches) {
    os << "\n  " << m.what << "(" << m.row << ", " << m.col << "): analytic " << m.analytic
       << ", finite difference " << m.finite_difference;
  }
  return os.str();
}

DerivativeCheckReport check_derivatives(NlpProblem& problem, const Eigen::VectorXd& x,
                                        const DerivativeCheckOptions& options) {
  DerivativeCheckReport report;
  Evaluator ev{problem, problem.dimensions()};
  const int n = ev.d.num_variables, me = ev.d.num_equalities, mi = ev.d.num_inequalities;
  if (x.size() != n) {
    report.ok = false;
    report.error = "x has size " + std::to_string(x.size()) + ", expected " + std::to_string(n);
    return report;
  }

  auto compare = [&](const char* what, int r, int c, double analytic, double fd) {
    const double err = std::abs(analytic - fd);
    const double rel = err / std::max(1.0, std::abs(fd));
    report.max_relative_error = std::max(report.max_relative_error, rel);
    if (err > options.absolute_tolerance + options.relative_tolerance * std::abs(fd)) {
      report.ok = false;
      report.mismatches.push_back({what, r, c, analytic, fd});
    }
  };

  Eigen::VectorXd grad;
  Eigen::MatrixXd jh, jg;
  if (!ev.first(x, grad, jh, jg)) {
    report.ok = false;
    report.error = "first-derivative callbacks failed at x";
    return report;
  }

  // First derivatives by central differences of the values.
  Eigen::VectorXd xp = x, xm = x, hp, hm, gp, gm;
  for (int j = 0; j < n; ++j) {
    const double step = options.step * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + step;
    xm[j] = x[j] - step;
    double fp = 0, fm = 0;
    if (!ev.values(xp, fp, hp, gp) || !ev.values(xm, fm, hm, gm)) {
      report.ok = false;
      report.error = "value callbacks failed near x[" + std::to_string(j) + "]";
      return report;
    }
    compare("gradient", 0, j, grad[j], (fp - fm) / (2 * step));
    for (int i = 0; i < me; ++i) compare("equality_jacobian", i, j, jh(i, j), (hp[i] - hm[i]) / (2 * step));
    for (int i = 0; i < mi; ++i) compare("inequality_jacobian", i, j, jg(i, j), (gp[i] - gm[i]) / (2 * step));
    xp[j] = xm[j] = x[j];
  }

  if (options.check_hessian) {
    // Hessian of the Lagrangian with random multipliers, by central
    // differences of its gradient ∇f + J_hᵀ w + J_gᵀ λ.
    std::mt19937 rng(options.seed);
    std::uniform_real_distribution<double> uni(0.5, 1.5);
    Eigen::VectorXd w(me), lam(mi);
    for (int i = 0; i < me; ++i) w[i] = uni(rng) * ((i % 2) ? -1.0 : 1.0);
    for (int i = 0; i < mi; ++i) lam[i] = uni(rng);
    const double sigma = uni(rng);
    const SparsityPattern hp_pattern = problem.hessian_pattern();
    Eigen::VectorXd hv(hp_pattern.nonzeros());
    if (hp_pattern.nonzeros() > 0 && !problem.hessian(x, sigma, w, lam, hv)) {
      report.ok = false;
      report.error = "Hessian callback failed at x";
      return report;
    }
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < hp_pattern.nonzeros(); ++k) {
      const int r = hp_pattern.rows[k], c = hp_pattern.cols[k];
      hess(r, c) += hv[k];
      if (r != c) hess(c, r) += hv[k];
    }
    auto lagrangian_gradient = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& out) {
      Eigen::VectorXd gr;
      Eigen::MatrixXd a, b;
      if (!ev.first(xx, gr, a, b)) return false;
      out = sigma * gr + a.transpose() * w + b.transpose() * lam;
      return true;
    };
    Eigen::VectorXd lp, lm;
    for (int j = 0; j < n; ++j) {
      const double step = options.step * std::max(1.0, std::abs(x[j]));
      xp[j] = x[j] + step;
      xm[j] = x[j] - step;
      if (!lagrangian_gradient(xp, lp) || !lagrangian_gradient(xm, lm)) {
        report.ok = false;
        report.error = "first-derivative callbacks failed near x[" + std::to_string(j) + "]";
        return report;
      }
      for (int i = j; i < n; ++i) compare("hessian", i, j, hess(i, j), (lp[i] - lm[i]) / (2 * step));
      xp[j] = xm[j] = x[j];
    }
  }
  std::sort(report.mismatches.begin(), report.mismatches.end(), [](const auto& a, const auto& b) {
    return std::abs(a.analytic - a.finite_difference) > std::abs(b.analytic - b.finite_difference);
  });
  if (report.mismatches.size() > 10) report.mismatches.resize(10);
  return report;
}

}  // namespace formation::solver
