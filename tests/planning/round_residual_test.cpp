// How far a round moved (round_residual.h): the plan everywhere, shares and
// prices only where the row has a price.
#include "formation/planning/round_residual.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

namespace formation::planning {
namespace {

using ByCoupling = std::map<CouplingKey, std::vector<double>>;

const CouplingKey kPair{2, CouplingKind::kCollision};

TEST(RoundResidual, ThePlanResidualIsTheLargestMoveOfAnyStage) {
  const std::vector<Eigen::Vector3d> before{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}};
  std::vector<Eigen::Vector3d> after = before;
  after[1] += Eigen::Vector3d(0, 3, 4);
  after[2] += Eigen::Vector3d(1, 0, 0);
  const RoundResidual r = round_residual(before, after, {}, {}, {}, {}, 1e-3);
  EXPECT_DOUBLE_EQ(r.plan_m, 5.0);
  EXPECT_EQ(r.share, 0.0);
  EXPECT_EQ(r.price, 0.0);
  ResidualTolerance tol;
  EXPECT_TRUE(r.within(tol));
  tol.plan_m = 4.0;
  EXPECT_FALSE(r.within(tol));
  EXPECT_TRUE(std::isinf(round_residual(before, {before[0]}, {}, {}, {}, {}, 1e-3).plan_m));
}

TEST(RoundResidual, SharesAndPricesCountOnlyWhereTheRowHasAPrice) {
  const std::vector<Eigen::Vector3d> plan{{0, 0, 0}, {1, 0, 0}};
  // Stage 0: unpriced on both rounds (an inactive row's barrier multiplier):
  // its share may swing; stage 1: priced, its share and price moved.
  const ByCoupling shares_before{{kPair, {0.5, 0.5}}}, shares_after{{kPair, {0.9, 0.53}}};
  const ByCoupling prices_before{{kPair, {1e-6, 0.010}}}, prices_after{{kPair, {3e-6, 0.012}}};
  const RoundResidual r = round_residual(plan, plan, shares_before, shares_after, prices_before, prices_after, 1e-3);
  EXPECT_NEAR(r.share, 0.03, 1e-12);
  EXPECT_NEAR(r.price, 0.002 / 0.012, 1e-12);
  EXPECT_TRUE(r.within(ResidualTolerance{}));
  // The same stage-1 move, with the price tripled: not settled.
  const ByCoupling prices_jump{{kPair, {1e-6, 0.030}}};
  EXPECT_FALSE(round_residual(plan, plan, shares_before, shares_after, prices_before, prices_jump, 1e-3)
                   .within(ResidualTolerance{}));
}

TEST(RoundResidual, ACouplingOfOnlyOneRoundIsAFullChange) {
  const std::vector<Eigen::Vector3d> plan{{0, 0, 0}};
  const ByCoupling none, one{{kPair, {0.5}}}, priced{{kPair, {0.01}}};
  const RoundResidual r = round_residual(plan, plan, none, one, none, priced, 1e-3);
  EXPECT_EQ(r.share, 1.0);
  EXPECT_EQ(r.price, 1.0);
  EXPECT_FALSE(r.within(ResidualTolerance{}));
}

}  // namespace
}  // namespace formation::planning
