// The one check per planner message (common/planning/messages.h).
#include "formation/planning/messages.h"

#include <gtest/gtest.h>

#include <limits>

namespace formation::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(MessageChecks, State) {
  StateMessage m{4, 10, 0, 0, {1, 2, 3}, 0.1, 40, true};
  EXPECT_EQ(check_state(m, 4), "");
  EXPECT_NE(check_state(m, 5).find("claims id 4 on UAV 5's topic"), std::string::npos);
  m.position.y() = kNaN;
  EXPECT_NE(check_state(m, 4).find("not finite"), std::string::npos);
  m.position.y() = 2;
  m.speed = 0;
  EXPECT_NE(check_state(m, 4).find("speed"), std::string::npos);
  m.speed = 40;
  m.step = -7;
  EXPECT_NE(check_state(m, 4).find("before the mission"), std::string::npos);
}

TEST(MessageChecks, Plan) {
  PlanMessage m{2, 3, 1, 0, std::vector<Eigen::Vector3d>(20, Eigen::Vector3d(1, 2, 3))};
  EXPECT_EQ(check_plan(m, 2, 20), "");
  EXPECT_NE(check_plan(m, 2, 19).find("has 20 stages, the horizon is 19"), std::string::npos);
  m.positions[7].z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(check_plan(m, 2, 20).find("not finite"), std::string::npos);
}

TEST(MessageChecks, Prices) {
  PriceMessage m{2, 3, 1, 0, {{1, CouplingKind::kCollision, std::vector<double>(4, 0.5), std::vector<double>(4, 0.5)}}};
  EXPECT_EQ(check_prices(m, 2, 4), "");
  EXPECT_NE(check_prices(m, 2, 5).find("not 5 stages long"), std::string::npos);
  auto bad = m;
  bad.couplings[0].price[1] = -1;
  EXPECT_NE(check_prices(bad, 2, 4).find("negative"), std::string::npos);
  bad = m;
  bad.couplings[0].share[0] = 0.0;
  EXPECT_NE(check_prices(bad, 2, 4).find("outside (0, 1)"), std::string::npos);
  bad = m;
  bad.couplings[0].other = 2;
  EXPECT_NE(check_prices(bad, 2, 4).find("with itself"), std::string::npos);
  EXPECT_FALSE(coupling_kind_from_wire(2).has_value());
  EXPECT_EQ(coupling_kind_from_wire(1), CouplingKind::kLink);
}

}  // namespace
}  // namespace formation::planning
