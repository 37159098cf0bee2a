#pragma once
// Adapts a small problem written once as a template over the scalar type
// into an NlpProblem with exact derivatives from Eigen's forward-mode
// AutoDiff (nested for the Hessian). Patterns are dense: this is for the
// Hock–Schittkowski test set (n <= 16), not for the formation model, which
// has hand-written sparse derivatives.
//
// A definition `Def` provides
//   static constexpr int kVariables, kEqualities, kInequalities;
//   static std::vector<double> start();            // x0
//   static std::vector<double> lower(), upper();   // may be empty: free
//   template <class T> static void evaluate(const Eigen::Matrix<T, -1, 1>& x,
//        T& f, Eigen::Matrix<T, -1, 1>& h, Eigen::Matrix<T, -1, 1>& g);  // g <= 0

#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "formation/solver/nlp_problem.h"

namespace formation::testing {

template <class Def>
class AutoDiffProblem final : public solver::NlpProblem {
 public:
  using AD1 = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD1, Eigen::Dynamic, 1>>;
  template <class T>
  using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  static constexpr int n = Def::kVariables, me = Def::kEqualities, mi = Def::kInequalities;

  solver::ProblemDimensions dimensions() const override { return {n, me, mi}; }

  void variable_bounds(Eigen::Ref<Eigen::VectorXd> lower,
                       Eigen::Ref<Eigen::VectorXd> upper) const override {
    const auto l = Def::lower(), u = Def::upper();
    for (int i = 0; i < n; ++i) {
      lower[i] = l.empty() ? -solver::kInfinity : l[static_cast<size_t>(i)];
      upper[i] = u.empty() ? solver::kInfinity : u[static_cast<size_t>(i)];
    }
  }
  void initial_point(Eigen::Ref<Eigen::VectorXd> x) const override {
    const auto x0 = Def::start();
    for (int i = 0; i < n; ++i) x[i] = x0[static_cast<size_t>(i)];
  }
  solver::SparsityPattern equality_jacobian_pattern() const override { return dense(me); }
  solver::SparsityPattern inequality_jacobian_pattern() const override { return dense(mi); }
  solver::SparsityPattern hessian_pattern() const override {
    solver::SparsityPattern p;
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r) p.add(r, c);
    return p;
  }

  bool objective(const Eigen::VectorXd& x, double& value) override {
    Vec<double> h(me), g(mi);
    Def::evaluate(Vec<double>(x), value, h, g);
    return true;
  }
  bool gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad) override {
    AD1 f;
    Vec<AD1> h(me), g(mi);
    Def::evaluate(seed1(x), f, h, g);
    grad = derivative_or_zero(f);
    return true;
  }
  bool equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> out) override {
    double f;
    Vec<double> h(me), g(mi);
    Def::evaluate(Vec<double>(x), f, h, g);
    out = h;
    return true;
  }
  bool inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> out) override {
    double f;
    Vec<double> h(me), g(mi);
    Def::evaluate(Vec<double>(x), f, h, g);
    out = g;
    return true;
  }
  bool equality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override {
    return jacobian(x, true, v);
  }
  bool inequality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> v) override {
    return jacobian(x, false, v);
  }
  bool hessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& w,
               const Eigen::VectorXd& lambda, Eigen::Ref<Eigen::VectorXd> values) override {
    Vec<AD2> xx(n);
    for (int i = 0; i < n; ++i) {
      xx[i].value() = AD1(x[i], n, i);
      xx[i].derivatives() = Vec<AD1>::Zero(n);
      for (int j = 0; j < n; ++j) xx[i].derivatives()[j].derivatives() = Eigen::VectorXd::Zero(n);
      xx[i].derivatives()[i] = AD1(1.0, Eigen::VectorXd::Zero(n));
    }
    AD2 f;
    Vec<AD2> h(me), g(mi);
    Def::evaluate(xx, f, h, g);
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
    accumulate(f, sigma, hess);
    for (int i = 0; i < me; ++i) accumulate(h[i], w[i], hess);
    for (int i = 0; i < mi; ++i) accumulate(g[i], lambda[i], hess);
    int k = 0;
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r) values[k++] = hess(r, c);
    return true;
  }

 private:
  static solver::SparsityPattern dense(int rows) {
    solver::SparsityPattern p;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < n; ++c) p.add(r, c);
    return p;
  }
  static Vec<AD1> seed1(const Eigen::VectorXd& x) {
    Vec<AD1> xx(n);
    for (int i = 0; i < n; ++i) xx[i] = AD1(x[i], n, i);
    return xx;
  }
  static Eigen::VectorXd derivative_or_zero(const AD1& a) {
    // A constant expression has an empty derivative vector.
    return a.derivatives().size() == n ? Eigen::VectorXd(a.derivatives())
                                       : Eigen::VectorXd::Zero(n);
  }
  static void accumulate(const AD2& a, double weight, Eigen::MatrixXd& hess) {
    if (a.derivatives().size() != n) return;
    for (int i = 0; i < n; ++i) {
      const auto& row = a.derivatives()[i].derivatives();
      if (row.size() == n) hess.row(i) += weight * row.transpose();
    }
  }
  bool jacobian(const Eigen::VectorXd& x, bool eq, Eigen::Ref<Eigen::VectorXd> values) {
    AD1 f;
    Vec<AD1> h(me), g(mi);
    Def::evaluate(seed1(x), f, h, g);
    const Vec<AD1>& c = eq ? h : g;
    int k = 0;
    for (int r = 0; r < c.size(); ++r) {
      const Eigen::VectorXd d = derivative_or_zero(c[r]);
      for (int j = 0; j < n; ++j) values[k++] = d[j];
    }
    return true;
  }
};

}  // namespace formation::testing
