// The mission's fault book (fault_state.h) and the radio's loss model
// (radio.h): what is refused and why, and loss that is deterministic and at
// the rate asked for.
#include "formation/mission/fault_state.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>

#include <fstream>

#include "paper_scenario.h"

namespace formation::mission {
namespace {

using planning::fixtures::paper;  // the paper mission (tests/planning/paper_scenario.h)

TEST(FaultState, RefusesWhatCannotApplyAndChangesNothing) {
  const model::Scenario s = paper();
  FaultState f(s, true);
  EXPECT_NE(f.kill(99).find("no UAV with id 99"), std::string::npos);
  EXPECT_NE(f.restore(1, 2).find("is not cut"), std::string::npos);
  EXPECT_NE(f.set_loss(1, 2, 1.5).find("[0, 1]"), std::string::npos);
  EXPECT_NE(f.set_loss_all(-0.1).find("[0, 1]"), std::string::npos);
  EXPECT_NE(f.cut(3, 3).find("two different"), std::string::npos);
  EXPECT_NE(f.rejoin(2).find("is not lost"), std::string::npos);
  EXPECT_FALSE(f.take_new_assignment());
  EXPECT_EQ(f.radio().loss(1, 2), 0.0);
  EXPECT_TRUE(f.cut(1, 2).empty());
  EXPECT_NE(f.cut(2, 1).find("already cut"), std::string::npos);
  EXPECT_TRUE(f.restore(2, 1).empty());
}

TEST(FaultState, EveryChangeOfMembershipIsANewEpoch) {
  const model::Scenario s = paper();
  FaultState f(s, true);
  EXPECT_TRUE(f.kill(3).empty());
  auto a = f.take_new_assignment();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->epoch, 1);
  EXPECT_FALSE(a->members.count(3));
  EXPECT_TRUE(f.radio().is_dead(3));
  EXPECT_NE(f.kill(3).find("already killed"), std::string::npos);
  EXPECT_NE(f.rejoin(3).find("does not come back"), std::string::npos);
  // Lost (silent) and back: out of the formation and in again, but never
  // dropped by the radio (a lost UAV that is still heard is still avoided).
  EXPECT_TRUE(f.lose(5).empty());
  a = f.take_new_assignment();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->epoch, 2);
  EXPECT_FALSE(a->members.count(5));
  EXPECT_FALSE(f.radio().is_dead(5));
  EXPECT_TRUE(f.rejoin(5).empty());
  a = f.take_new_assignment();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->epoch, 3);
  EXPECT_TRUE(a->members.count(5));
  EXPECT_FALSE(f.take_new_assignment()) << "once per change";
}

TEST(FaultState, WithoutReconfigurationTheFormationNeverChanges) {
  const model::Scenario s = paper();
  FaultState f(s, false);
  EXPECT_TRUE(f.kill(3).empty());
  EXPECT_FALSE(f.take_new_assignment());
  EXPECT_EQ(f.assignment().epoch, 0);
  EXPECT_TRUE(f.radio().is_dead(3));
}

TEST(Radio, LosesSamplesDeterministicallyAtTheRateAsked) {
  Radio a(1000, 0.3, 7), b(1000, 0.3, 7), other_seed(1000, 0.3, 8);
  int lost = 0, same = 0, differs = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const bool d = a.drops(1, 2, Channel::kRound, k / 4, k % 4);
    lost += d;
    same += d == b.drops(1, 2, Channel::kRound, k / 4, k % 4);
    differs += d != other_seed.drops(1, 2, Channel::kRound, k / 4, k % 4);
  }
  EXPECT_EQ(same, n);
  EXPECT_NEAR(lost / double(n), 0.3, 0.015);
  EXPECT_GT(differs, n / 10);
  // Direction matters: each receiver decides for itself.
  int asymmetric = 0;
  for (int k = 0; k < 1000; ++k) asymmetric += a.drops(1, 2, Channel::kState, k, 0) != a.drops(2, 1, Channel::kState, k, 0);
  EXPECT_GT(asymmetric, 100);
  a.set_loss(1, 2, 0.0);
  a.set_loss(3, 4, 1.0);
  EXPECT_FALSE(a.drops(2, 1, Channel::kRound, 5, 1));
  EXPECT_TRUE(a.drops(4, 3, Channel::kRound, 5, 1));
  a.set_loss_all(0.0);
  EXPECT_FALSE(a.drops(4, 3, Channel::kRound, 5, 1)) << "loss all clears the per-link values";
  EXPECT_THROW(a.set_loss(1, 2, 2.0), std::invalid_argument);
}

// events.csv reads back as written (a successor station replays it), and a
// line that does not parse is named.
TEST(EventsCsv, ReadsBackAsWrittenAndNamesABadLine) {
  // This process's own file (two suites may run at once), removed after.
  const std::string path = ::testing::TempDir() + "events-test-" + std::to_string(::getpid()) + ".csv";
  struct Removed {
    std::string path;
    ~Removed() { std::remove(path.c_str()); }
  } removed{path};
  const std::vector<MissionEvent> events = {{0, 0, "scenario", "at 0 set_loss all 0.1", "applied"},
                                            {12.5, 12, "operator", "add radar r9 at 1000,200 range 800", "applied"},
                                            {13, 13, "ground_station", "lost 4", "no report"},
                                            {14, 14, "dashboard", "cut 1 \"2\", 3", "refused: two UAV ids"}};
  write_events_csv(path, events);
  const auto back = read_events_csv(path);
  ASSERT_EQ(back.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_DOUBLE_EQ(back[i].t, events[i].t);
    EXPECT_EQ(back[i].step, events[i].step);
    EXPECT_EQ(back[i].source, events[i].source);
    EXPECT_EQ(back[i].command, events[i].command);
    EXPECT_EQ(back[i].outcome, events[i].outcome);
  }
  {
    std::ofstream out(path, std::ios::app);
    out << "15,x,operator,\"kill 2\",\"applied\"\n";
  }
  try {
    read_events_csv(path);
    FAIL() << "a step that is not a number was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 6"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formation::mission
