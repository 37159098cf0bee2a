#pragma once
// The Hock–Schittkowski problems the solver is verified on, defined once and
// shared by the tests (tests/solver) and the benchmark (tests/benchmark).
// Source: W. Hock and K. Schittkowski, Test Examples for Nonlinear
// Programming Codes, LNEMS 187, Springer 1981. Inequalities are written in
// this project's g(x) <= 0 form (HS uses c(x) >= 0, so g = −c).

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "formation/solver/nlp_problem.h"

namespace formation::testing {

struct TestProblem {
  std::string name;
  double known_optimum;  // published f*
  std::function<std::unique_ptr<solver::NlpProblem>()> make;
};

// For readable GoogleTest parameter names.
inline void PrintTo(const TestProblem& p, std::ostream* os) { *os << p.name; }

const std::vector<TestProblem>& hock_schittkowski_problems();
const TestProblem* find_test_problem(const std::string& name);

}  // namespace formation::testing
