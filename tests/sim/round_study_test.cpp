// The open-loop study of the rounds (round_study.h): what it measures is the
// gap of the joint plan the planners reached to the joint solve of the same
// snapshot, round by round, and with rounds that stop on a residual it ends
// where the last UAV stopped planning.

#include "formation/sim/round_study.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formation/model/scenario_file.h"

namespace formation::sim {
namespace {

model::Scenario study_scenario(const std::string& name) {
  return model::load_scenario(std::string(FORMATION_SCENARIO_DIR) + "/" + name + ".yaml");
}

// Fixed rounds: every live UAV plans every round, and where separation binds
// (crossing at step 10) the rounds cost at most a percent more than the
// joint solve (less is allowed: both are local solutions of a nonconvex
// problem, and here the rounds find a cheaper one) and never violate a pair
// row.
TEST(RoundStudy, FixedRoundsPlanEveryUavEveryRoundNearTheJointSolve) {
  const model::Scenario s = study_scenario("crossing");
  const OpenLoopStudy st = study_rounds(s, 10, planning::RoundLimits::fixed(4), SwarmOptions{});
  ASSERT_TRUE(st.joint_converged);
  EXPECT_GT(st.binding_collision, 0) << "separation should bind at this step";
  ASSERT_EQ(st.rounds.size(), 4u);
  for (const OpenLoopRound& r : st.rounds) {
    EXPECT_EQ(r.planned, static_cast<int>(s.uavs.size())) << "round " << r.round;
    EXPECT_TRUE(std::isfinite(r.gap));
    EXPECT_LT(r.gap, 0.01) << "round " << r.round;
    EXPECT_LE(r.max_violation_m, 0.0) << "round " << r.round;
  }
}

// Rounds that stop on a residual: on the paper mission, where nothing binds
// at step 5, every UAV settles within a few rounds; the study ends at the
// last round anyone planned, the UAVs planning never increase from round to
// round, and the plans it ends with are the joint solve's to within 0.1 %.
TEST(RoundStudy, TheResidualStopEndsTheStudyWhereTheLastUavStoppedPlanning) {
  const model::Scenario s = study_scenario("paper-six-uav");
  SwarmOptions flight;
  flight.until_settled = true;
  flight.rounds = 10;
  const OpenLoopStudy st = study_rounds(s, 5, flight.round_limits(), flight);
  ASSERT_TRUE(st.joint_converged);
  ASSERT_FALSE(st.rounds.empty());
  EXPECT_LT(st.rounds.size(), 10u) << "the paper mission's step 5 settles before the cap";
  for (size_t i = 1; i < st.rounds.size(); ++i) EXPECT_LE(st.rounds[i].planned, st.rounds[i - 1].planned);
  EXPECT_GT(st.rounds.back().planned, 0);
  EXPECT_LT(std::abs(st.rounds.back().gap), 1e-3);
}

}  // namespace
}  // namespace formation::sim
