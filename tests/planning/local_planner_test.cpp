// One UAV's planner on its own, and two of them wired by hand: the round
// protocol, the hold rule when a message is missed, refusals of
// inconsistent inputs, and the prices as sensitivities of the local optimum.
#include "formation/planning/local_planner.h"

#include <gtest/gtest.h>

#include "formation/model/formation_problem.h"
#include "formation/planning/coupling.h"
#include "formation/model/scenario_file.h"

namespace formation::planning {
namespace {

// Two UAVs whose slots coincide: they converge, and the separation binds.
const char* kConverging = R"(
name: converging-pair
time:    {dt: 1.0, duration: 60, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 80, comm_range: 10000, link_margin: 500, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
leader:  {position: [0, 0, 1500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, -150, 1500], heading_deg: 0, speed: 40, slot: [0, 0, 0], weight: 0.5}
  - {id: 2, role: reconnaissance, position: [0, 150, 1500],  heading_deg: 0, speed: 40, slot: [0, 0, 0], weight: 0.5}
threats: []
faults: []
)";

struct Pair {
  model::Scenario s = model::parse_scenario(kConverging, "converging-pair");
  mission::Radio radio{s.safety.comm_range};
  LocalPlanner a{s, 1, settings()}, b{s, 2, settings()};
  PlanMessage plan_a, plan_b;
  PriceMessage prices_a, prices_b;

  static PlannerSettings settings() {
    PlannerSettings p;
    p.solver = solver_settings_for(model::parse_scenario(kConverging, "converging-pair"));
    return p;
  }
  void open(int step) {
    const auto ra = a.open_step(step), rb = b.open_step(step);
    a.begin_step({{2, rb.state}}, radio);
    b.begin_step({{1, ra.state}}, radio);
    plan_a = ra.plan, plan_b = rb.plan, prices_a = ra.prices, prices_b = rb.prices;
  }
  // One round; `b_hears_a` false drops A's messages of the previous round for B.
  std::pair<RoundReport, RoundReport> round(int r, bool b_hears_a = true) {
    std::map<int, NeighbourRound> for_a{{2, {&plan_b, &prices_b}}}, for_b;
    if (b_hears_a) for_b[1] = {&plan_a, &prices_a};
    const RoundReport ra = a.plan_round(r, for_a), rb = b.plan_round(r, for_b);
    plan_a = a.plan_message(), plan_b = b.plan_message();
    prices_a = a.price_message(), prices_b = b.price_message();
    return {ra, rb};
  }
  double closest_approach() const {
    double d = 1e300;
    for (size_t k = 0; k < plan_a.positions.size(); ++k)
      d = std::min(d, (plan_a.positions[k] - plan_b.positions[k]).norm());
    return d;
  }
  // Flies a few steps with every message delivered, so the couplings bind.
  void fly_to(int steps) {
    for (int k = 0; k < steps; ++k) {
      open(k);
      for (int r = 1; r <= 3; ++r) round(r);
      a.fly();
      b.fly();
    }
  }
};

// A neighbour's plan made at step 3, taken at step 5 and held to step 7
// (its newer ones lost): at step 7 its stage k is the sent plan's k + 4,
// the last stages extrapolated along the plan's last leg, whether read
// through held_position or from the plan moved on (plan_held_to).
TEST(LocalPlanner, AHeldPlanIsReadAtTheStepItIsUsedIn) {
  PlanMessage m{2, 3, 1, 0, {}};
  for (int k = 0; k < 10; ++k) m.positions.push_back(Eigen::Vector3d(40.0 * k, 5, 1500));
  const double dt = 1;
  const model::Plan taken = plan_as_of(m, 5, dt);
  EXPECT_DOUBLE_EQ(taken.t0, 5.0);
  EXPECT_EQ(taken.positions[0], m.positions[2]);
  const model::VehicleState unused;
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(held_position(taken, 5, k, dt, unused), taken.positions[k]);
    const Eigen::Vector3d expected(40.0 * (k + 4), 5, 1500);
    EXPECT_TRUE(held_position(taken, 7, k, dt, unused).isApprox(expected)) << "stage " << k;
  }
  // Moved on to step 7, the plan reads the same at its own stages.
  const model::Plan moved = plan_held_to(taken, 7, dt, unused);
  EXPECT_DOUBLE_EQ(moved.t0, 7.0);
  ASSERT_EQ(moved.positions.size(), taken.positions.size());
  for (int k = 0; k < 10; ++k) EXPECT_EQ(moved.positions[k], held_position(taken, 7, k, dt, unused)) << "stage " << k;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(held_position(moved, 7, k, dt, unused), moved.positions[k]);
  EXPECT_EQ(plan_held_to(taken, 5, dt, unused).positions, taken.positions) << "already aligned";
}

TEST(LocalPlanner, ConvergingPairKeepsItsSeparationRoundAfterRound) {
  Pair p;
  for (int k = 0; k < 12; ++k) {
    p.open(k);
    for (int r = 1; r <= 3; ++r) {
      const auto [ra, rb] = p.round(r);
      EXPECT_TRUE(ra.usable && rb.usable) << "step " << k << " round " << r;
      EXPECT_FALSE(ra.held || rb.held);
      EXPECT_GE(p.closest_approach(), p.s.safety.d_min - 0.5) << "step " << k << " round " << r;
    }
    p.a.fly();
    p.b.fly();
    EXPECT_GE((p.a.state().position() - p.b.state().position()).norm(), p.s.safety.d_min - 0.5);
  }
  // They do converge: the plans' closest approach sits on d_min, so the
  // checks above were not slack.
  EXPECT_LT(p.closest_approach(), p.s.safety.d_min + 1.0);
  const auto& prices = p.a.prices();
  const auto it = prices.find({2, CouplingKind::kCollision});
  ASSERT_NE(it, prices.end());
  EXPECT_GT(*std::max_element(it->second.begin(), it->second.end()), 0.0) << "a binding split row has a price";
}

TEST(LocalPlanner, MissingANeighboursRoundGuardsThePairAndStaysSafe) {
  Pair p;
  p.fly_to(10);
  p.open(10);
  p.round(1);
  const PlanMessage b_before = p.plan_b;
  const model::VehicleState a_state = p.a.state();
  const auto [ra, rb] = p.round(2, /*b_hears_a=*/false);
  EXPECT_FALSE(ra.held);
  EXPECT_TRUE(ra.solved);
  EXPECT_EQ(rb.guarded, 1) << "B lacks A's round 1: the pair is guarded, not split";
  EXPECT_TRUE(rb.solved);
  EXPECT_FALSE(rb.held);
  // Each stage of B's plan is out of A's reach, or moved only away from it
  // (within the pin's radius toward it), or pinned to its round-1 plan.
  int held = 0;
  for (size_t k = 0; k < b_before.positions.size(); ++k) {
    const Reach reach = neighbour_reach(a_state, p.s.limits, p.s.time.dt, static_cast<int>(k), 0);
    const Eigen::Vector3d& before = b_before.positions[k];
    const Eigen::Vector3d moved = p.plan_b.positions[k] - before;
    const GuardRow g = guard_stage(CouplingKind::kCollision, before, reach, p.s.safety.d_min);
    switch (g.mode) {
      case GuardMode::kOutside:
        EXPECT_GE((p.plan_b.positions[k] - reach.centre).norm(), p.s.safety.d_min + reach.radius - 0.5) << k;
        break;
      case GuardMode::kAway: {
        // Toward no position in A's reach: the ball's nearest directions
        // make the angle α with a, so the move's part along a is at most
        // −sin α times its part across, plus the apex's shift.
        const double along = g.normal.dot(moved), across = (moved - along * g.normal).norm();
        const double cos_a = std::sqrt(1 - g.sin_angle * g.sin_angle);
        EXPECT_LE(g.sin_angle * across + cos_a * along, cos_a * kPinRadius + 0.05) << k;
        ++held;
        break;
      }
      default:
        EXPECT_LE(moved.norm(), kPinRadius + 0.05) << "stage " << k;
        ++held;
    }
  }
  EXPECT_GT(held, 0) << "the case is meant to guard closer than the reach";
  EXPECT_EQ(p.plan_b.round, 2);
  // A moved against B's round-1 plan, which B kept: still apart.
  EXPECT_GE(p.closest_approach(), p.s.safety.d_min - 0.5);
  // The next full round: both derive the split from the same two round-2
  // messages again (A's share wins where B's published one is stale).
  const auto [ra3, rb3] = p.round(3);
  EXPECT_FALSE(ra3.held || rb3.held);
  EXPECT_GE(p.closest_approach(), p.s.safety.d_min - 0.5);
  const auto& sa = p.prices_a.couplings, &sb = p.prices_b.couplings;
  ASSERT_EQ(sa.size(), 2u) << "a collision and a link coupling";
  ASSERT_EQ(sb.size(), 2u);
  for (size_t c = 0; c < sa.size(); ++c) {
    ASSERT_EQ(sa[c].kind, sb[c].kind);
    for (size_t k = 0; k < sa[c].share.size(); ++k)
      EXPECT_DOUBLE_EQ(sa[c].share[k], 1.0 - sb[c].share[k])
          << to_string(sa[c].kind) << ": the two shares of stage " << k << " add up to one";
  }
}

// A reconnaissance UAV inside a radar's range, its radar jammer on the line
// from the radar: the jammer's round-0 plan jams the radar for the UAV
// (R_eff = the burn-through range). Its round-1 plan is far outside its
// jamming range (the full range would apply), yet the UAV's round 2 keeps
// the round-0 geometry: every round of a step coordinates one problem, the
// joint reference's (docs/distributed.md, "Jamming and shielding"). The next
// step's first round sees the far plan, so the test would tell.
const char* kJammed = R"(
name: jammed
time:    {dt: 1.0, duration: 60, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 40, comm_range: 10000, link_margin: 500, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
leader:  {position: [0, 0, 2000], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000],    heading_deg: 0, speed: 40, slot: [0, 0, 0],       weight: 0.5}
  - {id: 2, role: radar_jammer,   position: [0, 1500, 1000], heading_deg: 0, speed: 40, slot: [0, 1500, -1000], weight: 0.5, target: radar-1}
threats:
  - {id: radar-1, type: radar, position: [0, 2500, 0], range: 5000, jammed_range: 1500}
faults: []
)";

std::vector<double> keep_out_ranges(const model::FormationProblem& problem) {
  std::vector<double> out;
  for (const auto& row : problem.data().rows)
    if (row.kind == model::RowKind::kKeepOut) out.push_back(row.bound);
  return out;
}

// A UAV and its radar jammer of kJammed, each with its planner.
struct Jammed {
  model::Scenario s = model::parse_scenario(kJammed, "jammed");
  mission::Radio radio{s.safety.comm_range};
  LocalPlanner uav{s, 1, settings(s)}, jammer{s, 2, settings(s)};
  static PlannerSettings settings(const model::Scenario& s) {
    PlannerSettings p;
    p.solver = solver_settings_for(s);
    return p;
  }
};

TEST(LocalPlanner, EveryRoundOfAStepSeesTheJammersRoundZeroPlans) {
  Jammed j;
  const model::Scenario& s = j.s;
  const mission::Radio& radio = j.radio;
  LocalPlanner &uav = j.uav, &jammer = j.jammer;
  const int K = s.time.horizon;
  const auto far_plan = [&](int step, int round) {
    PlanMessage m{2, step, round, 0, {}};
    for (int k = 0; k < K; ++k) m.positions.emplace_back(40.0 * (step + k + 1), 30000.0, 1000.0);
    return m;
  };
  const auto rounds_of_step = [&](int step, const PlanMessage& round0) {
    const auto ru = uav.open_step(step), rj = jammer.open_step(step);
    uav.begin_step({{2, rj.state}}, radio);
    const PriceMessage p0{2, step, 0, 0, {}};
    const RoundReport r1 = uav.plan_round(1, {{2, {&round0, &p0}}});
    EXPECT_EQ(r1.refused, 0) << (r1.refusals.empty() ? "" : r1.refusals.front());
    EXPECT_EQ(r1.stale, 0) << "the round-0 data was exact";
    const std::vector<double> first = keep_out_ranges(*uav.last_problem());
    const PlanMessage far = far_plan(step, 1);
    const PriceMessage p1{2, step, 1, 0, {}};
    const RoundReport second = uav.plan_round(2, {{2, {&far, &p1}}});
    EXPECT_TRUE(second.usable);
    EXPECT_EQ(second.stale, 0) << "the round-1 data was exact";
    uav.fly();
    jammer.fly();
    return std::make_pair(first, keep_out_ranges(*uav.last_problem()));
  };
  PlanMessage in_cone = jammer.open_step(0).plan;
  const auto [round1, round2] = rounds_of_step(0, in_cone);
  ASSERT_FALSE(round1.empty()) << "the UAV is within the radar's reach";
  // Jammed at the near stages (the UAV inside the jammer's cone); the
  // plans part slowly, so the last stages are out of it.
  EXPECT_EQ(round1.front(), 1500.0) << "the jammer's round-0 plan jams the radar";
  EXPECT_EQ(round2, round1) << "round 2 builds the radar rows from the round-0 plans, not round 1's";
  // A step whose round 0 is the far plan: the full range.
  const auto [next1, next2] = rounds_of_step(1, far_plan(1, 0));
  ASSERT_FALSE(next1.empty());
  for (double r : next1) EXPECT_EQ(r, 5000.0) << "no jamming from 30 km";
}

// The jammer's plan of step 0 jams the radar for its first three stages and
// leaves for 30 km from stage 3 on; every later sample of it is lost. At
// step 3 the UAV still holds that plan, and reads it where it puts the
// jammer now: three stages on, 30 km away, so the radar keeps its full
// range at every stage (read at its own stages, it would still be jammed).
TEST(LocalPlanner, AJammersHeldPlanSetsTheJammingWhereItPutsTheJammerNow) {
  Jammed j;
  const mission::Radio& radio = j.radio;
  LocalPlanner &uav = j.uav, &jammer = j.jammer;
  PlanMessage leaving = jammer.open_step(0).plan;
  for (size_t k = 3; k < leaving.positions.size(); ++k) leaving.positions[k] = {40.0 * (k + 1), 30000.0, 1000.0};
  const PriceMessage p0{2, 0, 0, 0, {}};
  uav.open_step(0);
  uav.begin_step({{2, jammer.open_step(0).state}}, radio);
  uav.plan_round(1, {{2, {&leaving, &p0}}});
  ASSERT_EQ(keep_out_ranges(*uav.last_problem()).front(), 1500.0) << "jammed at step 0";
  for (int step = 1; step <= 3; ++step) {
    uav.fly();
    uav.open_step(step);
    uav.begin_step({{2, jammer.open_step(step).state}}, radio);
    const RoundReport r = uav.plan_round(1, {});
    EXPECT_EQ(r.stale, 1) << "the jammer's samples are lost";
  }
  const std::vector<double> ranges = keep_out_ranges(*uav.last_problem());
  ASSERT_FALSE(ranges.empty());
  for (double range : ranges) EXPECT_EQ(range, 5000.0) << "the held plan puts the jammer 30 km away now";
}

TEST(LocalPlanner, InconsistentInputsAreRefusedNeverUsed) {
  Pair p;
  p.fly_to(3);
  p.open(3);
  p.round(1);
  // A plan from a later round than the one asked for, and prices with a
  // share outside (0, 1): each is refused, and the pair is guarded.
  PlanMessage future = p.plan_b;
  future.round = 5;
  PriceMessage bad_share = p.prices_b;
  bad_share.couplings.front().share[3] = 1.0;
  for (const auto& [plan, prices] : {std::pair{future, p.prices_b}, std::pair{p.plan_b, bad_share}}) {
    const RoundReport r = p.a.plan_round(2, {{2, {&plan, &prices}}});
    EXPECT_EQ(r.refused, 1);
    ASSERT_EQ(r.refusals.size(), 1u);
    EXPECT_EQ(r.guarded, 1) << "a refused input is a missing input: the pair is guarded";
  }
  EXPECT_NE(check_prices(bad_share, 2, 20).find("outside (0, 1)"), std::string::npos);
  EXPECT_TRUE(check_plan(future, 2, 20).empty()) << "well-formed on its own; refused for its round";
}

TEST(LocalPlanner, PricesForACouplingOnlyTheSenderHoldsAreIgnored) {
  // 5 km apart: in radio range (a backbone link) but beyond the collision
  // coupling range, so A has a link coupling with B and no collision one.
  std::string yaml = kConverging;
  yaml.replace(yaml.find("[0, 150, 1500]"), 14, "[0, 5000, 1500]");
  const model::Scenario s = model::parse_scenario(yaml, "far-pair");
  const mission::Radio radio(s.safety.comm_range);
  LocalPlanner a(s, 1, Pair::settings()), b(s, 2, Pair::settings());
  const auto ra = a.open_step(0), rb = b.open_step(0);
  a.begin_step({{2, rb.state}}, radio);
  b.begin_step({{1, ra.state}}, radio);
  b.plan_round(1, {{1, {&ra.plan, &ra.prices}}});
  PriceMessage claim = b.price_message();
  ASSERT_EQ(claim.couplings.size(), 1u);
  EXPECT_EQ(claim.couplings[0].kind, CouplingKind::kLink);
  claim.couplings.push_back(claim.couplings[0]);
  claim.couplings.back().kind = CouplingKind::kCollision;
  a.plan_round(1, {{2, {&rb.plan, &rb.prices}}});
  const PlanMessage b_plan = b.plan_message();
  const RoundReport r = a.plan_round(2, {{2, {&b_plan, &claim}}});
  // Under loss one side may couple a pair from an older state and the
  // other not (begin_step): the entry is counted and ignored, the link's
  // prices in the same message are used.
  EXPECT_EQ(r.refused, 0);
  EXPECT_EQ(r.one_sided, 1);
  EXPECT_FALSE(r.held);
}

TEST(LocalPlanner, AStateFromAnEarlierStepCouplesThePairConservatively) {
  // 2.35 km abeam: with fresh states the pair cannot come within 2 d_min
  // over the horizon (each can stray 0.8 km from flying straight on,
  // model/reach.h), but B's state is 15 steps old (its newer ones lost): B
  // may have strayed 1.8 km since, so A couples the pair for collision.
  // Older than a horizon, the state is not used at all.
  std::string yaml = kConverging;
  yaml.replace(yaml.find("[0, 150, 1500]"), 14, "[0, 2200, 1500]");
  const model::Scenario s = model::parse_scenario(yaml, "far-pair");
  const mission::Radio radio(s.safety.comm_range);
  LocalPlanner a(s, 1, Pair::settings()), b(s, 2, Pair::settings());
  auto rb = b.open_step(0);
  a.open_step(0);
  a.begin_step({{2, rb.state}}, radio);
  EXPECT_EQ(a.prices().count({2, CouplingKind::kCollision}), 0u);
  a.open_step(15);
  a.begin_step({{2, rb.state}}, radio);
  EXPECT_EQ(a.prices().count({2, CouplingKind::kCollision}), 1u);
  a.open_step(15 + s.time.horizon);
  a.begin_step({{2, rb.state}}, radio);
  EXPECT_TRUE(a.heard().empty());
}

TEST(LocalPlanner, PricesAreTheSensitivityOfTheLocalOptimumToItsRoom) {
  Pair p;
  p.fly_to(12);
  p.open(12);
  p.round(1);
  p.round(2);
  ASSERT_TRUE(p.a.last_problem());
  // The binding collision row of A's last problem with the largest price.
  const model::FormationProblemData data = p.a.last_problem()->data();
  const auto& lambda = p.a.last_solution().ineq_multipliers;
  int best = -1;
  for (size_t r = 0; r < data.rows.size(); ++r)
    if (data.rows[r].kind == model::RowKind::kHalfSpace && (best < 0 || lambda[r] > lambda[best])) best = static_cast<int>(r);
  ASSERT_GE(best, 0);
  const double price_per_metre = lambda[best] / data.rows[best].scale;
  ASSERT_GT(price_per_metre, 1e-6) << "the test needs a binding row";
  // Re-solve tightly with the row's bound moved by ±δ metres: the optimal
  // value changes by −price·δ to first order (the multiplier is dv*/dbound).
  const double delta = 0.05;
  const auto optimum = [&](double shift) {
    model::FormationProblemData d = data;
    d.rows[best].bound += shift;
    model::FormationProblem problem(d);
    solver::SolverSettings tight = solver_settings_for(p.s);
    tight.tolerance = 1e-9;
    tight.acceptable_tolerance = 1e-9;
    tight.max_iterations = 300;
    solver::InteriorPointSolver solver(tight);
    const auto result = solver.solve(problem, nullptr);
    EXPECT_TRUE(solver::succeeded(result.status)) << solver::to_string(result.status);
    double f = 0;
    problem.objective(result.solution.x, f);
    return std::pair{f, result.solution.ineq_multipliers[best] / d.rows[best].scale};
  };
  const auto [f_minus, price_minus] = optimum(-delta);
  const auto [f_plus, price_plus] = optimum(+delta);
  const auto [f0, price0] = optimum(0.0);
  const double slope = (f_plus - f_minus) / (2 * delta);
  EXPECT_NEAR(-slope, price0, 0.05 * price0 + 1e-9) << "f(-δ) " << f_minus << " f(0) " << f0 << " f(+δ) " << f_plus;
  // The planner publishes the multiplier of its loose (ξ = 0.01) solve: of
  // the right sign and order, not to the digit (docs/distributed.md).
  EXPECT_GT(price_per_metre, 0.2 * price0);
  EXPECT_LT(price_per_metre, 5.0 * price0);
  (void)price_minus;
  (void)price_plus;
}

}  // namespace
}  // namespace formation::planning
