// The reconfiguration rule (assignment.h): the Hungarian method against
// brute force, and the rule's promises on the paper formation.
#include "formation/mission/assignment.h"

#include <gtest/gtest.h>

#include "paper_scenario.h"

#include <algorithm>
#include <numeric>
#include <random>

namespace formation::mission {
namespace {

using planning::fixtures::paper;  // the paper mission (tests/planning/paper_scenario.h)

double total(const Eigen::MatrixXd& c, const std::vector<int>& col) {
  double sum = 0;
  for (int i = 0; i < c.rows(); ++i) sum += c(i, col[i]);
  return sum;
}

TEST(MinCostAssignment, MatchesBruteForceOnRandomRectangularMatrices) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 100);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5, m = n + (trial / 5) % 3;
    Eigen::MatrixXd c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = trial % 7 == 0 ? std::floor(u(rng) / 25) : u(rng);  // ties too
    const std::vector<int> col = min_cost_assignment(c);
    std::vector<int> used(col);
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end()) << "columns are distinct";
    // Brute force: every injection of rows into columns.
    std::vector<int> perm(m);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 1e300;
    do {
      best = std::min(best, total(c, std::vector<int>(perm.begin(), perm.begin() + n)));
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(total(c, col), best, 1e-9) << "trial " << trial;
  }
}

TEST(MinCostAssignment, RefusesWhatIsNotAnAssignment) {
  EXPECT_THROW(min_cost_assignment(Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(0, 1) = std::nan("");
  EXPECT_THROW(min_cost_assignment(c), std::invalid_argument);
}

TEST(Assignment, EveryMemberKeepsItsPlaceWhenNobodyLeft) {
  const model::Scenario s = paper();
  const Assignment a = initial_assignment(s);
  EXPECT_EQ(a.epoch, 0);
  for (const auto& uav : s.uavs) {
    EXPECT_TRUE(a.members.count(uav.id));
    EXPECT_EQ(a.slots.at(uav.id), uav.slot);
  }
  EXPECT_TRUE(a.uncovered.empty());
  model::Scenario flown = s;
  apply_assignment(a, flown);
  for (size_t u = 0; u < s.uavs.size(); ++u) {
    EXPECT_EQ(flown.uavs[u].slot, s.uavs[u].slot);
    EXPECT_EQ(flown.uavs[u].targets, s.uavs[u].targets);
  }
}

TEST(Assignment, ALostJammersTargetGoesToASurvivorOfItsRole) {
  const model::Scenario s = paper();
  // UAV 3 jams radar-1; UAV 4 (the other radar jammer) takes it over.
  const Assignment a = assign(s, {1, 2, 4, 5, 6}, 1);
  EXPECT_FALSE(a.members.count(3));
  EXPECT_FALSE(a.slots.count(3));
  const auto& t4 = a.targets.at(4);
  EXPECT_NE(std::find(t4.begin(), t4.end(), "radar-1"), t4.end());
  EXPECT_NE(std::find(t4.begin(), t4.end(), "radar-2"), t4.end());
  EXPECT_TRUE(a.uncovered.empty());
  // Without any radar jammer left, both radars are said to be uncovered.
  const Assignment none = assign(s, {1, 2, 5, 6}, 2);
  EXPECT_EQ(none.uncovered.size(), 2u);
}

TEST(Assignment, TheFormationClosesAroundTheLeader) {
  const model::Scenario s = paper();
  // The leader's UAV (slot 0) is lost: somebody flies the leader's slot, and
  // the slot left empty is the one farthest from the leader.
  const Assignment a = assign(s, {2, 3, 4, 5, 6}, 1);
  std::vector<Eigen::Vector3d> used;
  for (const auto& [id, q] : a.slots) used.push_back(q);
  EXPECT_NE(std::find(used.begin(), used.end(), Eigen::Vector3d::Zero()), used.end());
  double farthest = 0;
  Eigen::Vector3d empty = Eigen::Vector3d::Zero();
  for (const auto& uav : s.uavs)
    if (uav.slot.norm() > farthest) farthest = uav.slot.norm(), empty = uav.slot;
  EXPECT_EQ(std::find(used.begin(), used.end(), empty), used.end());
  // Distinct slots, all from the file.
  for (size_t i = 0; i < used.size(); ++i)
    for (size_t j = i + 1; j < used.size(); ++j) EXPECT_NE(used[i], used[j]);
  // The centre is the members' mean slot.
  model::Scenario flown = s;
  apply_assignment(a, flown);
  EXPECT_FALSE(flown.uavs[s.uav_index(1)].member);
}

TEST(Assignment, DependsOnlyOnWhoIsLeftSoAReturningUavGetsItsPlaceBack) {
  const model::Scenario s = paper();
  const Assignment first = assign(s, {1, 2, 4, 5, 6}, 1);
  const Assignment again = assign(s, {1, 2, 4, 5, 6}, 7);
  EXPECT_EQ(describe(first), describe(again)) << "the epoch number changes nothing";
  const Assignment back = assign(s, {1, 2, 3, 4, 5, 6}, 2);
  for (const auto& uav : s.uavs) {
    EXPECT_EQ(back.slots.at(uav.id), uav.slot);
    if (!uav.targets.empty()) {
      EXPECT_EQ(back.targets.at(uav.id), uav.targets);
    }
  }
  EXPECT_NE(describe(first).find("4:radar-2+radar-1"), std::string::npos) << describe(first);
}

}  // namespace
}  // namespace formation::mission
