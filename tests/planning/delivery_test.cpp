// Neighbour-only delivery (LocalPlanner::awaited / recipients): whoever a
// UAV waits for sends to it, under message loss too; far reconnaissance
// UAVs exchange nothing; jammers reach everyone; and at 48 UAVs the plan
// and price traffic is well below broadcast.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"
#include "formation/planning/local_planner.h"
#include "formation/mission/radio.h"
#include "planner_formation.h"

namespace {

using namespace formation;
using mission::Channel;
using planning::LocalPlanner;
using mission::Radio;
using planning::StateMessage;

using Formation = test::PlannerFormation;

bool sends(const LocalPlanner& from, int to) {
  const auto& r = from.recipients();
  return std::find(r.begin(), r.end(), to) != r.end();
}

TEST(Delivery, EveryAwaitedSenderSendsToTheReceiverAlsoUnderLoss) {
  Formation f(24, 400);
  for (double loss : {0.0, 0.2, 0.6}) {
    Radio radio(f.s.safety.comm_range, loss, 42);
    std::map<int, StateMessage> previous;
    long long awaited = 0;
    for (int step = 0; step < 6; ++step) {
      f.open(step, radio, previous);
      for (const auto& p : f.planners)
        for (int j : p->awaited()) {
          ++awaited;
          EXPECT_TRUE(sends(f.of(j), p->id())) << "loss " << loss << " step " << step << ": " << p->id()
                                              << " waits for " << j << ", which does not send to it";
        }
    }
    EXPECT_GT(awaited, 0);
  }
}

TEST(Delivery, FarReconnaissancePairsExchangeNothingAndJammersReachEveryone) {
  Formation f(24, 400);
  f.open_first_step();
  int far_pairs = 0;
  for (const auto& p : f.planners) {
    const bool jammer = f.s.uavs[p->index()].role != model::Role::kReconnaissance;
    if (jammer) {
      EXPECT_EQ(p->recipients().size(), f.s.uavs.size() - 1) << "jammer " << p->id();
    }
    for (const auto& q : f.planners) {
      if (q == p) continue;
      const bool q_jammer = f.s.uavs[q->index()].role != model::Role::kReconnaissance;
      const bool coupled = p->prices().count({q->id(), planning::CouplingKind::kCollision}) ||
                           p->prices().count({q->id(), planning::CouplingKind::kLink});
      EXPECT_EQ(p->awaited().count(q->id()) > 0, coupled || q_jammer) << p->id() << " / " << q->id();
      if (!jammer && !coupled) {
        EXPECT_FALSE(sends(*p, q->id())) << p->id() << " sends to uncoupled " << q->id();
        ++far_pairs;
      }
    }
  }
  EXPECT_GT(far_pairs, 0) << "the 24-UAV lattice has pairs that cannot meet within the horizon";
}

TEST(Delivery, TrafficGrowsWithCoupledNeighboursNotAllPairs) {
  Formation f(48, 400);
  f.open_first_step();
  size_t sent = 0;
  for (const auto& p : f.planners) sent += p->recipients().size();
  const size_t all = f.planners.size() * (f.planners.size() - 1);
  EXPECT_LT(sent, all * 3 / 4) << sent << " of " << all;
}

}  // namespace
