#include "hs_problems.h"

#include <cmath>

#include "autodiff_problem.h"

namespace formation::testing {
namespace {

template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
using std::cos;
using std::exp;
using std::log;
using std::sin;
using std::sqrt;

// Squares a scalar. Called through `sq = square<T>` inside each evaluate() so
// AutoDiff expression arguments are evaluated into T first.
template <class T>
T square(const T& a) {
  return a * a;
}

// Each problem: dimensions, start, bounds (empty = free), evaluate().
struct Hs006 {
  static constexpr int kVariables = 2, kEqualities = 1, kInequalities = 0;
  static std::vector<double> start() { return {-1.2, 1.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = sq(T(1.0) - x[0]);
    h[0] = 10.0 * (x[1] - sq(x[0]));
  }
};

struct Hs007 {
  static constexpr int kVariables = 2, kEqualities = 1, kInequalities = 0;
  static std::vector<double> start() { return {2.0, 2.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = log(T(1.0) + sq(x[0])) - x[1];
    h[0] = sq(T(1.0) + sq(x[0])) + sq(x[1]) - 4.0;
  }
};

struct Hs010 {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {-10.0, 10.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = x[0] - x[1];
    g[0] = 3.0 * sq(x[0]) - 2.0 * x[0] * x[1] + sq(x[1]) - 1.0;
  }
};

struct Hs011 {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {4.9, 0.1}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0] - 5.0) + sq(x[1]) - 25.0;
    g[0] = sq(x[0]) - x[1];
  }
};

// Degenerate: at x* = (1, 0) the constraint gradient vanishes and no KKT
// multiplier exists (LICQ and MFCQ fail).
struct Hs013 {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {-2.0, -2.0}; }
  static std::vector<double> lower() { return {0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0] - 2.0) + sq(x[1]);
    g[0] = x[1] - (T(1.0) - x[0]) * (T(1.0) - x[0]) * (T(1.0) - x[0]);
  }
};

struct Hs014 {
  static constexpr int kVariables = 2, kEqualities = 1, kInequalities = 1;
  static std::vector<double> start() { return {2.0, 2.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0] - 2.0) + sq(x[1] - 1.0);
    h[0] = x[0] - 2.0 * x[1] + 1.0;
    g[0] = 0.25 * sq(x[0]) + sq(x[1]) - 1.0;
  }
};

struct Hs015 {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 2;
  static std::vector<double> start() { return {-2.0, 1.0}; }
  static std::vector<double> lower() { return {-solver::kInfinity, -solver::kInfinity}; }
  static std::vector<double> upper() { return {0.5, solver::kInfinity}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = 100.0 * sq(x[1] - sq(x[0])) + sq(T(1.0) - x[0]);
    g[0] = T(1.0) - x[0] * x[1];
    g[1] = -(x[0] + sq(x[1]));
  }
};

struct Hs021 {
  static constexpr int kVariables = 2, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {-1.0, -1.0}; }
  static std::vector<double> lower() { return {2.0, -50.0}; }
  static std::vector<double> upper() { return {50.0, 50.0}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = 0.01 * sq(x[0]) + sq(x[1]) - 100.0;
    g[0] = -(10.0 * x[0] - x[1] - 10.0);
  }
};

struct Hs035 {
  static constexpr int kVariables = 3, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {0.5, 0.5, 0.5}; }
  static std::vector<double> lower() { return {0.0, 0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = 9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2] + 2.0 * sq(x[0]) + 2.0 * sq(x[1]) + sq(x[2]) +
        2.0 * x[0] * x[1] + 2.0 * x[0] * x[2];
    g[0] = x[0] + x[1] + 2.0 * x[2] - 3.0;
  }
};

struct Hs039 {
  static constexpr int kVariables = 4, kEqualities = 2, kInequalities = 0;
  static std::vector<double> start() { return {2.0, 2.0, 2.0, 2.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = -x[0];
    h[0] = x[1] - x[0] * x[0] * x[0] - sq(x[2]);
    h[1] = sq(x[0]) - x[1] - sq(x[3]);
  }
};

struct Hs040 {
  static constexpr int kVariables = 4, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {0.8, 0.8, 0.8, 0.8}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = -x[0] * x[1] * x[2] * x[3];
    h[0] = x[0] * x[0] * x[0] + sq(x[1]) - 1.0;
    h[1] = sq(x[0]) * x[3] - x[2];
    h[2] = sq(x[3]) - x[1];
  }
};

// Rosen–Suzuki.
struct Hs043 {
  static constexpr int kVariables = 4, kEqualities = 0, kInequalities = 3;
  static std::vector<double> start() { return {0.0, 0.0, 0.0, 0.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0]) + sq(x[1]) + 2.0 * sq(x[2]) + sq(x[3]) - 5.0 * x[0] - 5.0 * x[1] -
        21.0 * x[2] + 7.0 * x[3];
    g[0] = -(8.0 - sq(x[0]) - sq(x[1]) - sq(x[2]) - sq(x[3]) - x[0] + x[1] - x[2] + x[3]);
    g[1] = -(10.0 - sq(x[0]) - 2.0 * sq(x[1]) - sq(x[2]) - 2.0 * sq(x[3]) + x[0] + x[3]);
    g[2] = -(5.0 - 2.0 * sq(x[0]) - sq(x[1]) - sq(x[2]) - 2.0 * x[0] + x[1] + x[3]);
  }
};

struct Hs044 {
  static constexpr int kVariables = 4, kEqualities = 0, kInequalities = 6;
  static std::vector<double> start() { return {0.0, 0.0, 0.0, 0.0}; }
  static std::vector<double> lower() { return {0.0, 0.0, 0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    f = x[0] - x[1] - x[2] - x[0] * x[2] + x[0] * x[3] + x[1] * x[2] - x[1] * x[3];
    g[0] = x[0] + 2.0 * x[1] - 8.0;
    g[1] = 4.0 * x[0] + x[1] - 12.0;
    g[2] = 3.0 * x[0] + 4.0 * x[1] - 12.0;
    g[3] = 2.0 * x[2] + x[3] - 8.0;
    g[4] = x[2] + 2.0 * x[3] - 8.0;
    g[5] = x[2] + x[3] - 5.0;
  }
};

struct Hs051 {
  static constexpr int kVariables = 5, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {2.5, 0.5, 2.0, -1.0, 0.5}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = sq(x[0] - x[1]) + sq(x[1] + x[2] - 2.0) + sq(x[3] - 1.0) + sq(x[4] - 1.0);
    h[0] = x[0] + 3.0 * x[1] - 4.0;
    h[1] = x[2] + x[3] - 2.0 * x[4];
    h[2] = x[1] - x[4];
  }
};

struct Hs052 {
  static constexpr int kVariables = 5, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {2.0, 2.0, 2.0, 2.0, 2.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = sq(4.0 * x[0] - x[1]) + sq(x[1] + x[2] - 2.0) + sq(x[3] - 1.0) + sq(x[4] - 1.0);
    h[0] = x[0] + 3.0 * x[1];
    h[1] = x[2] + x[3] - 2.0 * x[4];
    h[2] = x[1] - x[4];
  }
};

struct Hs053 {
  static constexpr int kVariables = 5, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {2.0, 2.0, 2.0, 2.0, 2.0}; }
  static std::vector<double> lower() { return {-10.0, -10.0, -10.0, -10.0, -10.0}; }
  static std::vector<double> upper() { return {10.0, 10.0, 10.0, 10.0, 10.0}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = sq(x[0] - x[1]) + sq(x[1] + x[2] - 2.0) + sq(x[3] - 1.0) + sq(x[4] - 1.0);
    h[0] = x[0] + 3.0 * x[1];
    h[1] = x[2] + x[3] - 2.0 * x[4];
    h[2] = x[1] - x[4];
  }
};

struct Hs065 {
  static constexpr int kVariables = 3, kEqualities = 0, kInequalities = 1;
  static std::vector<double> start() { return {-5.0, 5.0, 0.0}; }
  static std::vector<double> lower() { return {-4.5, -4.5, -5.0}; }
  static std::vector<double> upper() { return {4.5, 4.5, 5.0}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0] - x[1]) + sq(x[0] + x[1] - 10.0) / 9.0 + sq(x[2] - 5.0);
    g[0] = sq(x[0]) + sq(x[1]) + sq(x[2]) - 48.0;
  }
};

struct Hs071 {
  static constexpr int kVariables = 4, kEqualities = 1, kInequalities = 1;
  static std::vector<double> start() { return {1.0, 5.0, 5.0, 1.0}; }
  static std::vector<double> lower() { return {1.0, 1.0, 1.0, 1.0}; }
  static std::vector<double> upper() { return {5.0, 5.0, 5.0, 5.0}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>& g) {
    const auto sq = square<T>;
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    h[0] = sq(x[0]) + sq(x[1]) + sq(x[2]) + sq(x[3]) - 40.0;
    g[0] = 25.0 - x[0] * x[1] * x[2] * x[3];
  }
};

struct Hs072 {
  static constexpr int kVariables = 4, kEqualities = 0, kInequalities = 2;
  static std::vector<double> start() { return {1.0, 1.0, 1.0, 1.0}; }
  static std::vector<double> lower() { return {0.001, 0.001, 0.001, 0.001}; }
  static std::vector<double> upper() { return {4e5, 3e5, 2e5, 1e5}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    f = 1.0 + x[0] + x[1] + x[2] + x[3];
    g[0] = 4.0 / x[0] + 2.25 / x[1] + 1.0 / x[2] + 0.25 / x[3] - 0.0401;
    g[1] = 0.16 / x[0] + 0.36 / x[1] + 0.64 / x[2] + 0.64 / x[3] - 0.010085;
  }
};

struct Hs076 {
  static constexpr int kVariables = 4, kEqualities = 0, kInequalities = 3;
  static std::vector<double> start() { return {0.5, 0.5, 0.5, 0.5}; }
  static std::vector<double> lower() { return {0.0, 0.0, 0.0, 0.0}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0]) + 0.5 * sq(x[1]) + sq(x[2]) + 0.5 * sq(x[3]) - x[0] * x[2] + x[2] * x[3] - x[0] -
        3.0 * x[1] + x[2] - x[3];
    g[0] = x[0] + 2.0 * x[1] + x[2] + x[3] - 5.0;
    g[1] = 3.0 * x[0] + x[1] + 2.0 * x[2] - x[3] - 4.0;
    g[2] = -(x[1] + 4.0 * x[2] - 1.5);
  }
};

struct Hs078 {
  static constexpr int kVariables = 5, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {-2.0, 1.5, 2.0, -1.0, -1.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = x[0] * x[1] * x[2] * x[3] * x[4];
    h[0] = sq(x[0]) + sq(x[1]) + sq(x[2]) + sq(x[3]) + sq(x[4]) - 10.0;
    h[1] = x[1] * x[2] - 5.0 * x[3] * x[4];
    h[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + 1.0;
  }
};

struct Hs080 {
  static constexpr int kVariables = 5, kEqualities = 3, kInequalities = 0;
  static std::vector<double> start() { return {-2.0, 2.0, 2.0, -1.0, -1.0}; }
  static std::vector<double> lower() { return {-2.3, -2.3, -3.2, -3.2, -3.2}; }
  static std::vector<double> upper() { return {2.3, 2.3, 3.2, 3.2, 3.2}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    f = exp(x[0] * x[1] * x[2] * x[3] * x[4]);
    h[0] = sq(x[0]) + sq(x[1]) + sq(x[2]) + sq(x[3]) + sq(x[4]) - 10.0;
    h[1] = x[1] * x[2] - 5.0 * x[3] * x[4];
    h[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + 1.0;
  }
};

struct Hs100 {
  static constexpr int kVariables = 7, kEqualities = 0, kInequalities = 4;
  static std::vector<double> start() { return {1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0] - 10.0) + 5.0 * sq(x[1] - 12.0) + sq(sq(x[2])) + 3.0 * sq(x[3] - 11.0) +
        10.0 * sq(x[4]) * sq(x[4]) * sq(x[4]) + 7.0 * sq(x[5]) + sq(sq(x[6])) -
        4.0 * x[5] * x[6] - 10.0 * x[5] - 8.0 * x[6];
    g[0] = -(127.0 - 2.0 * sq(x[0]) - 3.0 * sq(sq(x[1])) - x[2] - 4.0 * sq(x[3]) - 5.0 * x[4]);
    g[1] = -(282.0 - 7.0 * x[0] - 3.0 * x[1] - 10.0 * sq(x[2]) - x[3] + x[4]);
    g[2] = -(196.0 - 23.0 * x[0] - sq(x[1]) - 6.0 * sq(x[5]) + 8.0 * x[6]);
    g[3] = -(-4.0 * sq(x[0]) - sq(x[1]) + 3.0 * x[0] * x[1] - 2.0 * sq(x[2]) - 5.0 * x[5] +
             11.0 * x[6]);
  }
};

struct Hs108 {
  static constexpr int kVariables = 9, kEqualities = 0, kInequalities = 13;
  static std::vector<double> start() { return std::vector<double>(9, 1.0); }
  static std::vector<double> lower() {
    std::vector<double> l(9, -solver::kInfinity);
    l[8] = 0.0;
    return l;
  }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = -0.5 * (x[0] * x[3] - x[1] * x[2] + x[2] * x[8] - x[4] * x[8] + x[4] * x[7] -
                x[5] * x[6]);
    g[0] = sq(x[2]) + sq(x[3]) - 1.0;
    g[1] = sq(x[8]) - 1.0;
    g[2] = sq(x[4]) + sq(x[5]) - 1.0;
    g[3] = sq(x[0]) + sq(x[1] - x[8]) - 1.0;
    g[4] = sq(x[0] - x[4]) + sq(x[1] - x[5]) - 1.0;
    g[5] = sq(x[0] - x[6]) + sq(x[1] - x[7]) - 1.0;
    g[6] = sq(x[2] - x[4]) + sq(x[3] - x[5]) - 1.0;
    g[7] = sq(x[2] - x[6]) + sq(x[3] - x[7]) - 1.0;
    g[8] = sq(x[6]) + sq(x[7] - x[8]) - 1.0;
    g[9] = -(x[0] * x[3] - x[1] * x[2]);
    g[10] = -(x[2] * x[8]);
    g[11] = x[4] * x[8];
    g[12] = -(x[4] * x[7] - x[5] * x[6]);
  }
};

struct Hs113 {
  static constexpr int kVariables = 10, kEqualities = 0, kInequalities = 8;
  static std::vector<double> start() { return {2, 3, 5, 5, 1, 2, 7, 3, 6, 10}; }
  static std::vector<double> lower() { return {}; }
  static std::vector<double> upper() { return {}; }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = sq(x[0]) + sq(x[1]) + x[0] * x[1] - 14.0 * x[0] - 16.0 * x[1] + sq(x[2] - 10.0) +
        4.0 * sq(x[3] - 5.0) + sq(x[4] - 3.0) + 2.0 * sq(x[5] - 1.0) + 5.0 * sq(x[6]) +
        7.0 * sq(x[7] - 11.0) + 2.0 * sq(x[8] - 10.0) + sq(x[9] - 7.0) + 45.0;
    g[0] = -(105.0 - 4.0 * x[0] - 5.0 * x[1] + 3.0 * x[6] - 9.0 * x[7]);
    g[1] = -(-10.0 * x[0] + 8.0 * x[1] + 17.0 * x[6] - 2.0 * x[7]);
    g[2] = -(8.0 * x[0] - 2.0 * x[1] - 5.0 * x[8] + 2.0 * x[9] + 12.0);
    g[3] = -(-3.0 * sq(x[0] - 2.0) - 4.0 * sq(x[1] - 3.0) - 2.0 * sq(x[2]) + 7.0 * x[3] + 120.0);
    g[4] = -(-5.0 * sq(x[0]) - 8.0 * x[1] - sq(x[2] - 6.0) + 2.0 * x[3] + 40.0);
    g[5] = -(-0.5 * sq(x[0] - 8.0) - 2.0 * sq(x[1] - 4.0) - 3.0 * sq(x[4]) + x[5] + 30.0);
    g[6] = -(-sq(x[0]) - 2.0 * sq(x[1] - 2.0) + 2.0 * x[0] * x[1] - 14.0 * x[4] + 6.0 * x[5]);
    g[7] = -(3.0 * x[0] - 6.0 * x[1] - 12.0 * sq(x[8] - 8.0) + 7.0 * x[9]);
  }
};

struct Hs118 {
  static constexpr int kVariables = 15, kEqualities = 0, kInequalities = 29;
  static std::vector<double> start() {
    return {20, 55, 15, 20, 60, 20, 20, 60, 20, 20, 60, 20, 20, 60, 20};
  }
  static std::vector<double> lower() { return {8, 43, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}; }
  static std::vector<double> upper() {
    return {21, 57, 16, 90, 120, 60, 90, 120, 60, 90, 120, 60, 90, 120, 60};
  }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>&, Vec<T>& g) {
    const auto sq = square<T>;
    f = T(0.0);
    for (int k = 0; k < 5; ++k) {
      f += 2.3 * x[3 * k] + 0.0001 * sq(x[3 * k]) + 1.7 * x[3 * k + 1] +
           0.0001 * sq(x[3 * k + 1]) + 2.2 * x[3 * k + 2] + 0.00015 * sq(x[3 * k + 2]);
    }
    // Ramping limits 0 <= x_{3j+i} − x_{3j−3+i} + 7 <= 13 (14 for the second
    // unit), consistent with the published x* and f* = 664.82045.
    int r = 0;
    for (int j = 1; j <= 4; ++j) {
      for (int i = 0; i < 3; ++i) {
        const double upper = i == 1 ? 14.0 : 13.0;
        const T d = x[3 * j + i] - x[3 * (j - 1) + i] + 7.0;
        g[r++] = -d;
        g[r++] = d - upper;
      }
    }
    g[r++] = -(x[0] + x[1] + x[2] - 60.0);
    g[r++] = -(x[3] + x[4] + x[5] - 50.0);
    g[r++] = -(x[6] + x[7] + x[8] - 70.0);
    g[r++] = -(x[9] + x[10] + x[11] - 85.0);
    g[r++] = -(x[12] + x[13] + x[14] - 100.0);
  }
};

struct Hs119 {
  static constexpr int kVariables = 16, kEqualities = 8, kInequalities = 0;
  static std::vector<double> start() { return std::vector<double>(16, 10.0); }
  static std::vector<double> lower() { return std::vector<double>(16, 0.0); }
  static std::vector<double> upper() { return std::vector<double>(16, 5.0); }
  template <class T>
  static void evaluate(const Vec<T>& x, T& f, Vec<T>& h, Vec<T>&) {
    const auto sq = square<T>;
    // a_ij: upper-triangular 0/1 coupling pattern of the objective.
    static const int a[16][16] = {
        {1, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1},
        {0, 1, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0},
        {0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 0, 0},
        {0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0},
        {0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1},
        {0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0},
        {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0},
        {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1}};
    // b (8 x 16) and c (8) of the linear equalities B x = c.
    static const double b[8][16] = {
        {0.22, 0.20, 0.19, 0.25, 0.15, 0.11, 0.12, 0.13, 1, 0, 0, 0, 0, 0, 0, 0},
        {-1.46, 0, -1.30, 1.82, -1.15, 0, 0.80, 0, 0, 1, 0, 0, 0, 0, 0, 0},
        {1.29, -0.89, 0, 0, -1.16, -0.96, 0, -0.49, 0, 0, 1, 0, 0, 0, 0, 0},
        {-1.10, -1.06, 0.95, -0.54, 0, -1.78, -0.41, 0, 0, 0, 0, 1, 0, 0, 0, 0},
        {0, 0, 0, -1.43, 1.51, 0.59, -0.33, -0.43, 0, 0, 0, 0, 1, 0, 0, 0},
        {0, -1.72, -0.33, 0, 1.62, 1.24, 0.21, -0.26, 0, 0, 0, 0, 0, 1, 0, 0},
        {1.12, 0, 0, 0.31, 0, 0, 1.12, 0, -0.36, 0, 0, 0, 0, 0, 1, 0},
        {0, 0.45, 0.26, -1.10, 0.58, 0, -1.03, 0.10, 0, 0, 0, 0, 0, 0, 0, 1}};
    static const double c[8] = {2.5, 1.1, -3.1, -3.5, 1.3, 2.1, 2.3, -1.5};
    Vec<T> q(16);
    for (int i = 0; i < 16; ++i) q[i] = sq(x[i]) + x[i] + 1.0;
    f = T(0.0);
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        if (a[i][j]) f += q[i] * q[j];
    for (int r = 0; r < 8; ++r) {
      T sum = T(-c[r]);
      for (int j = 0; j < 16; ++j)
        if (b[r][j] != 0.0) sum += b[r][j] * x[j];
      h[r] = sum;
    }
  }
};

template <class Def>
TestProblem entry(const char* name, double optimum) {
  return {name, optimum, [] { return std::make_unique<AutoDiffProblem<Def>>(); }};
}

}  // namespace

const std::vector<TestProblem>& hock_schittkowski_problems() {
  static const std::vector<TestProblem> problems = {
      entry<Hs006>("HS006", 0.0),
      entry<Hs007>("HS007", -std::sqrt(3.0)),
      entry<Hs010>("HS010", -1.0),
      entry<Hs011>("HS011", -8.498464223),
      entry<Hs013>("HS013", 1.0),
      entry<Hs014>("HS014", 9.0 - 23.0 * std::sqrt(7.0) / 8.0),
      entry<Hs015>("HS015", 306.5),
      entry<Hs021>("HS021", -99.96),
      entry<Hs035>("HS035", 1.0 / 9.0),
      entry<Hs039>("HS039", -1.0),
      entry<Hs040>("HS040", -0.25),
      entry<Hs043>("HS043", -44.0),
      entry<Hs044>("HS044", -15.0),
      entry<Hs051>("HS051", 0.0),
      entry<Hs052>("HS052", 1859.0 / 349.0),
      entry<Hs053>("HS053", 176.0 / 43.0),
      entry<Hs065>("HS065", 0.9535288567),
      entry<Hs071>("HS071", 17.0140173),
      entry<Hs072>("HS072", 727.67937),
      entry<Hs076>("HS076", -103.0 / 22.0),
      entry<Hs078>("HS078", -2.91970041),
      entry<Hs080>("HS080", 0.0539498478),
      entry<Hs100>("HS100", 680.6300573),
      entry<Hs108>("HS108", -0.8660254038),
      entry<Hs113>("HS113", 24.3062091),
      entry<Hs118>("HS118", 664.8204500),
      entry<Hs119>("HS119", 244.899698),
  };
  return problems;
}

const TestProblem* find_test_problem(const std::string& name) {
  for (const auto& p : hock_schittkowski_problems())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace formation::testing
