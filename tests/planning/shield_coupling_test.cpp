// A missile jammer's shield coupled to the jammer's variable
// (planning/shield_coupling.h): the term a jammer takes into its cost is
// the sensitivity of its beneficiary's re-solved cost to the shield's
// position, and the delivery it needs (every UAV to the missile jammers it
// is heard by) is kept under loss.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "formation/mission/radio.h"
#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario_file.h"
#include "formation/planning/local_planner.h"
#include "formation/planning/shield_coupling.h"
#include "formation/solver/interior_point_solver.h"
#include "near_threats_scenario.h"
#include "planner_formation.h"

namespace formation::planning {
namespace {

// The beneficiary's (UAV 1's) optimal cost with every stage of its shield
// moved by `offset` from the jammer's plan.
double beneficiary_cost(const model::WorldSnapshot& w, const Eigen::Vector3d& offset,
                        model::Plan* solution = nullptr) {
  model::FormationProblemData data = model::build_local(w, 0, {1, 2}, model::Policy::kFormation);
  for (auto& term : data.exposure)
    if (term.has_jammer) term.jammer += offset;
  model::FormationProblem problem(std::move(data));
  solver::SolverSettings settings = solver::SolverSettings::strict();
  settings.tolerance = 1e-11;
  settings.acceptable_tolerance = 1e-11;
  solver::InteriorPointSolver solver(settings);
  const solver::SolverResult r = solver.solve(problem);
  EXPECT_EQ(r.status, solver::SolverStatus::kSolved) << r.message;
  if (solution) *solution = model::plan_of(problem, r.solution.x, 0, w.t);
  return problem.vehicle_objective(r.solution.x, 0);
}

TEST(ShieldCoupling, TheJammersTermIsTheSensitivityOfItsBeneficiarysOptimalCost) {
  model::Scenario s = formation::fixtures::near_threats();
  s.shield = model::ShieldModel::kCoupled;
  const model::WorldSnapshot w = model::initial_world(s);
  const int jammer = 2, beneficiary = 0;
  ASSERT_EQ(shielding_jammer(s, s.threats[1], w.states), jammer);
  model::Plan optimum;
  beneficiary_cost(w, Eigen::Vector3d::Zero(), &optimum);

  // The jammer's problem with the beneficiary's exposure at its optimum;
  // its gradient in the jammer's positions, less that of the same problem
  // without the term, at the jammer's plan.
  const std::vector<model::ExposureTerm> terms =
      beneficiary_terms(s, jammer, beneficiary, w.plans[beneficiary], optimum, w.states, w.t);
  ASSERT_FALSE(terms.empty());
  model::FormationProblemData own = model::build_local(w, jammer, {0, 1}, model::Policy::kFormation);
  model::FormationProblemData with = own;
  with.exposure.insert(with.exposure.end(), terms.begin(), terms.end());
  model::FormationProblem p_own(std::move(own)), p_with(std::move(with));
  Eigen::VectorXd x(p_with.dimensions().num_variables);
  p_with.initial_point(x);
  for (int k = 0; k < s.time.horizon; ++k)
    x.segment<3>(p_with.var(k, 0) + model::FormationProblem::kPx) = w.plans[jammer].positions[k];
  Eigen::VectorXd g_own(x.size()), g_with(x.size());
  ASSERT_TRUE(p_own.gradient(x, g_own));
  ASSERT_TRUE(p_with.gradient(x, g_with));

  const double h = 0.5;  // [m]
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(axis);
    double price = 0;  // the jammer's term's derivative along d, every stage moved alike
    for (int k = 0; k < s.time.horizon; ++k)
      price += (g_with - g_own).segment<3>(p_with.var(k, 0) + model::FormationProblem::kPx).dot(d);
    const double fd = (beneficiary_cost(w, h * d) - beneficiary_cost(w, -h * d)) / (2 * h);
    EXPECT_NEAR(price, fd, 1e-3 * std::abs(fd) + 1e-9) << "direction " << d.transpose();
    EXPECT_GT(std::abs(fd), 1e-4) << "the shield must matter to the beneficiary here";
  }
}

// Every UAV sends its rounds to the missile jammers it is heard by, and a
// missile jammer waits for every UAV it hears: whoever a UAV waits for
// still sends to it, also when round-0 states are lost.
TEST(ShieldCoupling, AMissileJammerHearsFromEveryUavThatHearsItAlsoUnderLoss) {
  test::PlannerFormation f(12, 400, model::ShieldModel::kCoupled);
  const model::Scenario& s = f.s;
  int missile_jammers = 0;
  for (const auto& uav : s.uavs) missile_jammers += uav.role == model::Role::kMissileJammer;
  ASSERT_GT(missile_jammers, 0);
  for (double loss : {0.0, 0.4}) {
    const mission::Radio radio(s.safety.comm_range, loss, 11);
    std::map<int, StateMessage> previous;
    for (int step = 0; step < 4; ++step) {
      f.open(step, radio, previous);
      for (const auto& p : f.planners) {
        const bool missile_jammer = s.uavs[p->index()].role == model::Role::kMissileJammer;
        if (missile_jammer) {
          for (const auto& [id, distance] : p->heard()) EXPECT_TRUE(p->awaited().count(id)) << p->id() << " does not read " << id;
        }
        for (int j : p->awaited()) {
          const auto& r = f.of(j).recipients();
          EXPECT_TRUE(std::find(r.begin(), r.end(), p->id()) != r.end())
              << "loss " << loss << " step " << step << ": " << p->id() << " waits for " << j << ", which does not send";
        }
      }
    }
  }
}

}  // namespace
}  // namespace formation::planning
