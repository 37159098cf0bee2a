// Which states go to whom (planning/state_scope.h): a pair exchanges states
// until it held two of one step, stays in scope while it could be within
// radio range, leaves it on both sides at once, and comes back on both sides
// at once; and in a formation spread beyond its radio range, no UAV left out of scope
// would have been heard.

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"
#include "formation/planning/local_planner.h"
#include "formation/mission/radio.h"
#include "formation/planning/state_scope.h"

namespace {

using namespace formation;
using planning::StateMessage;
using planning::StateScope;

StateMessage state_of(int id, int step, double x, double y, double heading, double speed) {
  StateMessage m;
  m.id = id;
  m.step = step;
  m.position = Eigen::Vector3d(x, y, 1000);
  m.heading = heading;
  m.speed = speed;
  return m;
}

constexpr double kDt = 1.0, kRange = 1000.0;

TEST(StateScope, ExchangesWithEveryoneUntilAPairHeldTwoStates) {
  const StateScope scope(model::VehicleLimits{}, kDt, kRange);
  EXPECT_TRUE(scope.exchanges(2, 0));
  EXPECT_TRUE(scope.exchanges(2, 100));
}

TEST(StateScope, APairOutOfReachLeavesAndRejoinsOnBothSidesAtTheSameStep) {
  // Flying apart, 5 km apart at step 10: out of scope until the two reaches
  // could close the 4 km beyond the radio's range.
  const model::VehicleLimits limits;
  StateScope a(limits, kDt, kRange), b(limits, kDt, kRange);
  const StateMessage a10 = state_of(1, 10, 0, 0, M_PI, 40), b10 = state_of(2, 10, 5000, 0, 0, 40);
  a.held(10, a10, b10);
  b.held(10, b10, a10);
  EXPECT_TRUE(a.exchanges(2, 10));  // the step held itself was exchanged
  int left = -1, back = -1;
  for (int k = 11; k < 400; ++k) {
    ASSERT_EQ(a.exchanges(2, k), b.exchanges(1, k)) << "step " << k;
    if (!a.exchanges(2, k) && left < 0) left = k;
    if (left >= 0 && a.exchanges(2, k)) {
      back = k;
      break;
    }
  }
  EXPECT_EQ(left, 11);
  ASSERT_GT(back, left);
  // Back when both could have flown the 4 km gap: at v_max 80 m/s that is
  // at least 25 steps of the two together.
  EXPECT_GE(back - 10, 25);
}

TEST(StateScope, APairThatCouldMeetWithinRangeStaysInScope) {
  StateScope a(model::VehicleLimits{}, kDt, kRange);
  // 900 m apart and closing head on at 40 m/s each: within range until
  // well after they pass (1 900 m at 80 m/s together: step 23).
  a.held(0, state_of(1, 0, 0, 0, 0, 40), state_of(2, 0, 900, 0, M_PI, 40));
  for (int k = 1; k <= 23; ++k) EXPECT_TRUE(a.exchanges(2, k)) << "step " << k;
}

TEST(StateScope, AForgottenPeerIsInScopeAgain) {
  StateScope a(model::VehicleLimits{}, kDt, kRange);
  a.held(0, state_of(1, 0, 0, 0, M_PI, 40), state_of(2, 0, 9000, 0, 0, 40));
  ASSERT_FALSE(a.exchanges(2, 1));
  a.forget(2);
  EXPECT_TRUE(a.exchanges(2, 1));
}

// Planners of a lattice four times as wide as its radio range, opened step
// after step with every state offered (as the in-process swarm offers
// them): pairs agree on who is in scope, some pairs are out of it, and
// none of those would have been heard.
TEST(StateScope, PlannersLeaveOutOnlyUavsBeyondRadioRange) {
  model::GeneratorOptions g;
  g.uavs = 12;
  g.spacing = 800;
  g.comm_range = 900;
  const model::Scenario s = model::parse_scenario(model::generate_scenario_yaml(g), "generated");
  planning::PlannerSettings settings;
  settings.solver = planning::solver_settings_for(s);
  std::vector<std::unique_ptr<planning::LocalPlanner>> planners;
  for (const auto& uav : s.uavs) planners.push_back(std::make_unique<planning::LocalPlanner>(s, uav.id, settings));
  const mission::Radio radio(s.safety.comm_range);
  int left_out = 0;
  for (int step = 0; step < 6; ++step) {
    std::map<int, StateMessage> now;
    for (auto& p : planners) now[p->id()] = p->open_step(step).state;
    for (auto& p : planners)
      for (auto& q : planners)
        if (p != q) {
          ASSERT_EQ(p->exchanges_state(q->id(), step), q->exchanges_state(p->id(), step));
          if (!p->exchanges_state(q->id(), step)) {
            ++left_out;
            EXPECT_GT((now.at(p->id()).position - now.at(q->id()).position).norm(), s.safety.comm_range);
          }
        }
    for (auto& p : planners) {
      std::map<int, StateMessage> heard = now;
      heard.erase(p->id());
      p->begin_step(heard, radio);
      for (const auto& [id, d] : p->heard()) EXPECT_TRUE(p->exchanges_state(id, step));
    }
    for (auto& p : planners) p->fly();
  }
  EXPECT_GT(left_out, 0);
}

}  // namespace
