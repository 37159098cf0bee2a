// Finite-difference checks of every constraint and cost of the formation
// model, first and second derivatives, on problems where each row kind and
// the missile exposure term are present.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/threat_geometry.h"
#include "formation/solver/derivative_checker.h"
#include "near_threats_scenario.h"

namespace formation::model {
namespace {

// A point off the rollout: perturbed so no row sits at a kink; the elastic
// variables (e and the fallback slacks) as given (0), or `e` where the test
// wants them inside.
Eigen::VectorXd test_point(FormationProblem& problem, double e = 0.0) {
  Eigen::VectorXd x(problem.dimensions().num_variables);
  problem.initial_point(x);
  Eigen::VectorXd noise = Eigen::VectorXd::Random(x.size());
  const int stage_block = problem.horizon() * problem.num_vehicles() * FormationProblem::kVarsPerStage;
  for (int i = 0; i < x.size(); ++i) {
    if (i >= stage_block) {  // the fallback slacks, as e
      x[i] = e;
      continue;
    }
    const int field = i % FormationProblem::kVarsPerStage;
    const double scale = field == FormationProblem::kOmega ? 0.01 : field == FormationProblem::kPsi ? 0.05
                       : field == FormationProblem::kE     ? 0.0
                                                           : 3.0;
    x[i] += scale * noise[i];
    if (field == FormationProblem::kE && e > 0) x[i] = e;
  }
  return x;
}

std::set<RowKind> kinds(const FormationProblem& p) {
  std::set<RowKind> out;
  for (const auto& r : p.data().rows) out.insert(r.kind);
  return out;
}

TEST(ModelDerivatives, CentralizedProblemMatchesFiniteDifferences) {
  const Scenario s = fixtures::near_threats();
  FormationProblem problem(build_centralized(initial_world(s), Policy::kFormation));
  const auto present = kinds(problem);
  for (RowKind k : {RowKind::kSpeedIncrease, RowKind::kSpeedDecrease, RowKind::kTerrain,
                    RowKind::kKeepOut, RowKind::kPairCollision, RowKind::kPairLink})
    EXPECT_TRUE(present.count(k)) << "row kind missing from the test problem: " << to_string(k);
  EXPECT_FALSE(problem.data().exposure.empty());
  const auto report = solver::check_derivatives(problem, test_point(problem));
  EXPECT_TRUE(report.ok) << report.summary();
}

// The joint reference's link fallback: every pair-link row elastic, its
// Jacobian with the vehicle's e between the two UAVs' positions.
TEST(ModelDerivatives, ElasticLinkRowsMatchFiniteDifferences) {
  const Scenario s = fixtures::near_threats();
  FormationProblemData data = build_centralized(initial_world(s), Policy::kFormation);
  int links = 0;
  for (auto& row : data.rows) {
    if (row.kind != RowKind::kPairLink) continue;
    row.elastic = Elastic::kOnThreatSlack;
    ++links;
  }
  ASSERT_GT(links, 0);
  FormationProblem problem(std::move(data));
  const Eigen::VectorXd x = test_point(problem, 1e-3);
  const auto report = solver::check_derivatives(problem, x);
  EXPECT_TRUE(report.ok) << report.summary();
  // e lowers each elastic link row by exactly its value.
  FormationProblemData rigid_data = problem.data();
  for (auto& row : rigid_data.rows) row.elastic = Elastic::kRigid;
  FormationProblem rigid(std::move(rigid_data));
  Eigen::VectorXd g(problem.dimensions().num_inequalities), g_rigid(g.size());
  problem.inequalities(x, g);
  rigid.inequalities(x, g_rigid);
  for (size_t r = 0; r < problem.data().rows.size(); ++r)
    if (problem.data().rows[r].kind == RowKind::kPairLink) {
      EXPECT_NEAR(g_rigid[static_cast<int>(r)] - g[static_cast<int>(r)], 1e-3, 1e-12);
    }
}

// The energy-model cost (weights.energy) beside the quadratic one, and the
// ablations' problems, which drop or change rows.
TEST(ModelDerivatives, EnergyCostAndAblationsMatchFiniteDifferences) {
  Scenario s = fixtures::near_threats();
  s.weights.energy = 2e-5;
  for (Policy policy : {Policy::kFormation, Policy::kNoLinks, Policy::kNoJamming, Policy::kNaive}) {
   for (double e : {0.0, 2e-5}) {
    s.weights.energy = e;
    FormationProblem problem(build_centralized(initial_world(s), policy));
    const auto present = kinds(problem);
    EXPECT_EQ(present.count(RowKind::kPairLink) > 0, policy != Policy::kNoLinks && policy != Policy::kNaive);
    // A step of 1e-5: the no-jamming problem's objective is larger (the
    // jammers far from threats they no longer work against), and at 1e-6
    // its central differences are round-off bound (the error grows as the
    // step shrinks, in every policy: 1e-7 fails for the paper model too).
    solver::DerivativeCheckOptions options;
    options.step = 1e-5;
    const auto report = solver::check_derivatives(problem, test_point(problem), options);
    EXPECT_TRUE(report.ok) << "policy " << static_cast<int>(policy) << ", energy weight " << e << ": "
                           << report.summary();
   }
  }
  s.weights.energy = 2e-5;
  // The term is the energy model: at v = 30 m/s, (c1 v³ + c2 / v) dt.
  FormationProblem one(build_centralized(initial_world(s), Policy::kFormation));
  Eigen::VectorXd x(one.dimensions().num_variables);
  one.initial_point(x);
  const double before = one.vehicle_objective(x, 0);
  s.weights.energy = 0;
  FormationProblem none(build_centralized(initial_world(s), Policy::kFormation));
  double energy = 0;
  for (int k = 0; k < s.time.horizon; ++k) {
    const double v = x[one.var(k, 0) + FormationProblem::kV];
    energy += (s.energy.c1 * v * v * v + s.energy.c2 / v) * s.time.dt;
  }
  EXPECT_NEAR(before - none.vehicle_objective(x, 0), s.uavs[0].weight * 2e-5 * energy, 1e-9 * (1 + energy));
  // Finite everywhere, also at v = 0 outside the bounds (the model's c2/v
  // is not), weighted or not: a NaN there once broke the agents' method.
  for (FormationProblem* p : {&one, &none}) {
    Eigen::VectorXd z = x;
    z[p->var(0, 0) + FormationProblem::kV] = 0;
    double f = 0;
    ASSERT_TRUE(p->objective(z, f));
    EXPECT_TRUE(std::isfinite(f));
    Eigen::VectorXd g(z.size());
    ASSERT_TRUE(p->gradient(z, g));
    EXPECT_TRUE(g.allFinite());
  }
}

// A shield coupled to the jammer's variable (model.shield: coupled): in the
// joint problem each shielded exposure term couples the exposed UAV's and
// the jammer's positions; in the jammer's local problem the exposed UAV is
// data. Both match finite differences, and the coupled term's value is the
// frozen term's with the shield at the jammer's position.
TEST(ModelDerivatives, CoupledShieldMatchesFiniteDifferences) {
  Scenario s = fixtures::near_threats();
  s.shield = ShieldModel::kCoupled;
  FormationProblem joint(build_centralized(initial_world(s), Policy::kFormation));
  int coupled = 0;
  for (const auto& term : joint.data().exposure) coupled += term.jammer_vehicle >= 0;
  ASSERT_GT(coupled, 0);
  const Eigen::VectorXd x = test_point(joint);
  solver::DerivativeCheckOptions options;
  options.step = 1e-5;
  const auto report = solver::check_derivatives(joint, x, options);
  EXPECT_TRUE(report.ok) << report.summary();

  FormationProblemData frozen_data = joint.data();
  for (auto& term : frozen_data.exposure)
    if (term.jammer_vehicle >= 0) {
      term.jammer = joint.position(x, term.stage, term.jammer_vehicle);
      term.jammer_vehicle = -1;
    }
  FormationProblem frozen(std::move(frozen_data));
  double f_joint = 0, f_frozen = 0;
  ASSERT_TRUE(joint.objective(x, f_joint));
  ASSERT_TRUE(frozen.objective(x, f_frozen));
  EXPECT_NEAR(f_joint, f_frozen, 1e-12 * std::abs(f_frozen));

  // The jammer's (UAV 3's) own problem with UAV 1's exposure in it, UAV 1
  // at points around the shield's cone and the site.
  const WorldSnapshot w = initial_world(s);
  FormationProblemData data = build_local(w, 2, {0, 1}, Policy::kFormation);
  const Threat& site = s.threats[1];
  for (int k = 0; k < data.horizon; ++k) {
    ExposureTerm term;
    term.stage = k;
    term.vehicle = -1;
    term.exposed = site.position + Eigen::Vector3d(600 + 150 * k, 40.0 * (k - 3), 800);
    term.weight = 0.4;
    term.site = site.position;
    term.range = site.range;
    term.cos_aperture = std::cos(site.aperture_deg * M_PI / 180.0);
    term.has_jammer = true;
    term.jammer_uav = 2;
    term.jammer_vehicle = 0;
    data.exposure.push_back(term);
  }
  FormationProblem local(std::move(data));
  const auto local_report = solver::check_derivatives(local, test_point(local), options);
  EXPECT_TRUE(local_report.ok) << local_report.summary();
}

TEST(ModelDerivatives, LocalProblemMatchesFiniteDifferences) {
  const Scenario s = fixtures::near_threats();
  const WorldSnapshot w = initial_world(s);
  FormationProblemData data = build_local(w, 0, {1, 2}, Policy::kFormation);
  // The planner's coupling rows and a price term (common/planning/), one of each per stage.
  for (int k = 0; k < data.horizon; ++k) {
    data.rows.push_back({RowKind::kHalfSpace, k, 0, -1, Eigen::Vector3d(0.6, 0.8, 0), 300.0 + 40 * k, 40, -1,
                         row_tag(RowKind::kHalfSpace, s.uavs[0].id, s.uavs[1].id)});
    data.rows.push_back({RowKind::kBall, k, 0, -1, w.plans[0].positions[k] + Eigen::Vector3d(100, 0, 0), 900, 1,
                         -1, row_tag(RowKind::kBall, s.uavs[0].id, s.uavs[2].id)});
    data.linear_costs.push_back({k, 0, Eigen::Vector3d(0.01, -0.02, 0.005)});
    InequalityRow away;  // a guarded stage's cone, its apex a few metres off the plan
    away.kind = RowKind::kAwayCone;
    away.stage = k;
    away.point = w.plans[0].positions[k] + Eigen::Vector3d(2, 1.5, -0.5);
    away.axis = Eigen::Vector3d(0.8, 0.1, 0.2).normalized();
    away.bound = 40;
    away.cone_sin = 0.6;
    away.cone_smoothing = 0.2;
    away.tag = row_tag(RowKind::kAwayCone, s.uavs[0].id, s.uavs[2].id);
    data.rows.push_back(away);
  }
  FormationProblem problem(std::move(data));
  const auto present = kinds(problem);
  EXPECT_TRUE(present.count(RowKind::kHalfSpace));
  EXPECT_TRUE(present.count(RowKind::kBall));
  EXPECT_TRUE(present.count(RowKind::kAwayCone));
  const auto report = solver::check_derivatives(problem, test_point(problem));
  EXPECT_TRUE(report.ok) << report.summary();

  // The last fallback's rows (common/planning/round_problem.h): the guards
  // elastic too, each divided by its scale.
  FormationProblemData elastic_data = problem.data();
  for (auto& row : elastic_data.rows) {
    if (row.kind == RowKind::kBall) row.scale = 7.5;
    if (row.kind == RowKind::kAwayCone) row.scale = 0.4;
    // The half-spaces on e, the guards on the fallback slack.
    row.elastic = row.kind == RowKind::kHalfSpace ? Elastic::kOnThreatSlack
                  : row.kind == RowKind::kBall || row.kind == RowKind::kAwayCone ? Elastic::kOnFallbackSlack
                                                                                   : Elastic::kRigid;
  }
  FormationProblem elastic(std::move(elastic_data));
  ASSERT_TRUE(elastic.has_fallback_slack());
  EXPECT_EQ(elastic.dimensions().num_variables, problem.dimensions().num_variables + elastic.horizon());
  Eigen::VectorXd x = test_point(elastic, 1e-3);
  for (int k = 0; k < elastic.horizon(); ++k) x[elastic.fallback_slack(k, 0)] = 2e-3;
  const auto elastic_report = solver::check_derivatives(elastic, x);
  EXPECT_TRUE(elastic_report.ok) << elastic_report.summary();
  // The value is the rigid row's divided by its scale, less its slack: e
  // (1e-3) for the half-spaces, the fallback slack (2e-3) for the guards.
  Eigen::VectorXd g(elastic.dimensions().num_inequalities), g_rigid(g.size());
  elastic.inequalities(x, g);
  problem.inequalities(x, g_rigid);
  for (size_t r = 0; r < elastic.data().rows.size(); ++r) {
    const InequalityRow& row = elastic.data().rows[r];
    if (row.elastic == Elastic::kRigid) continue;
    const bool guard = row.kind != RowKind::kHalfSpace;
    EXPECT_NEAR(g[static_cast<int>(r)], g_rigid[static_cast<int>(r)] / (guard ? row.scale : 1.0) - (guard ? 2e-3 : 1e-3),
                1e-12)
        << to_string(row.kind);
  }
}

// The smoothed cone row never admits a point the exact cone (apex `point`,
// half-angle 90° − α around −axis) does not: its guard's safety argument
// is the exact cone's.
TEST(ModelRows, AnAwayConeRowLiesInsideItsCone) {
  const Scenario s = fixtures::near_threats();
  const WorldSnapshot w = initial_world(s);
  FormationProblemData data = build_local(w, 0, {}, Policy::kFormation);
  data.rows.clear();
  InequalityRow away;
  away.kind = RowKind::kAwayCone;
  away.point = w.plans[0].positions[0];
  away.axis = Eigen::Vector3d(0.3, -0.9, 0.3).normalized();
  away.bound = 100;
  away.cone_sin = 0.8;
  away.cone_smoothing = 0.05;
  data.rows.push_back(away);
  FormationProblem problem(std::move(data));
  Eigen::VectorXd x(problem.dimensions().num_variables);
  problem.initial_point(x);
  Eigen::VectorXd g(1);
  const double cos_a = std::sqrt(1 - 0.64);
  int admitted = 0, refused = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double size = trial % 4 == 0 ? 0.1 : 30.0;  // near the apex too, where ε rounds it
    const Eigen::Vector3d u = size * Eigen::Vector3d::Random();
    x.segment<3>(problem.var(0, 0) + FormationProblem::kPx) = away.point + u;
    ASSERT_TRUE(problem.inequalities(x, g));
    const double along = away.axis.dot(u), across = (u - along * away.axis).norm();
    const bool in_cone = away.cone_sin * across + cos_a * along <= 0;
    if (g[0] <= 0) {
      EXPECT_TRUE(in_cone) << "u = " << u.transpose();
      ++admitted;
    } else {
      ++refused;
    }
    // Away from the apex the row is the cone: the rounding costs at most ε sin α.
    if (in_cone && away.cone_sin * across + cos_a * along < -away.cone_sin * away.cone_smoothing) {
      EXPECT_LE(g[0], 0) << "u = " << u.transpose();
    }
  }
  EXPECT_GT(admitted, 200);
  EXPECT_GT(refused, 200);
}

TEST(ModelDerivatives, FootprintIndicatorGradientAndHessian) {
  const Scenario s = fixtures::near_threats();
  const Threat& hill = s.threats[2];
  const double h = 1e-4;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(250, 0), Eigen::Vector2d(400, 30),
                                  Eigen::Vector2d(120, -150), Eigen::Vector2d(600, 400)}) {
    const SmoothValue2 v = footprint_indicator(hill, 200, p.x(), p.y());
    for (int a = 0; a < 2; ++a) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[a] = h;
      const SmoothValue2 hi = footprint_indicator(hill, 200, p.x() + e.x(), p.y() + e.y());
      const SmoothValue2 lo = footprint_indicator(hill, 200, p.x() - e.x(), p.y() - e.y());
      EXPECT_NEAR((hi.value - lo.value) / (2 * h), v.gradient[a], 1e-7);
      for (int b = 0; b < 2; ++b)
        EXPECT_NEAR((hi.gradient[b] - lo.gradient[b]) / (2 * h), v.hessian(b, a), 1e-7);
    }
  }
  // Over the exact footprint the indicator is at least σ(5).
  EXPECT_GT(footprint_indicator(hill, 0, 250 + 0.99 * 150 * std::cos(M_PI / 5), 0).value, 0.99);
}

// The footprint a problem keeps (its polygon computed once) gives the
// indicator's bits: the value alone (a constraint row) as with its
// derivatives, and the exact polygon as inside_polygon.
TEST(ModelDerivatives, AKeptFootprintGivesTheIndicatorsBits) {
  Threat hill;
  hill.kind = ThreatKind::kMountain;
  hill.center = Eigen::Vector2d(250, 0);
  hill.radius = 150;
  hill.sides = 7;
  hill.rotation_deg = 12;
  const MountainFootprint kept(hill, 200);
  for (double x = -200; x <= 700; x += 37.5)
    for (double y = -450; y <= 450; y += 41.25) {
      const SmoothValue2 fresh = footprint_indicator(hill, 200, x, y), held = kept.indicator(x, y);
      EXPECT_EQ(held.value, fresh.value) << x << ", " << y;
      EXPECT_EQ(kept.value(x, y), fresh.value) << x << ", " << y;
      EXPECT_EQ(held.gradient, fresh.gradient) << x << ", " << y;
      EXPECT_EQ(held.hessian, fresh.hessian) << x << ", " << y;
      EXPECT_EQ(MountainFootprint(hill, 0).contains(x, y), inside_polygon(hill, x, y)) << x << ", " << y;
    }
  EXPECT_TRUE(MountainFootprint(hill, 0).contains(250, 0));
  EXPECT_FALSE(MountainFootprint(hill, 0).contains(250 + 151, 0));
}

}  // namespace
}  // namespace formation::model
