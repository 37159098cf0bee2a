// The agent's mailbox: samples kept per (step, round), so a round always
// reads exactly the neighbour round it asks for; the threat map only once a
// revision is complete; commands due at their step.

#include "mailbox.h"

#include <gtest/gtest.h>
#include "formation/model/scenario_file.h"

namespace {

using formation::agent::History;
using formation::agent::Mailbox;
using formation::agent::Stamp;
namespace msg = formation::msg;

formation::planning::PlanMessage plan(int id, int step, int round) {
  formation::planning::PlanMessage p;
  p.id = id;
  p.step = step;
  p.round = round;
  return p;
}

TEST(Mailbox, ARoundReadsExactlyTheRoundItAsksFor) {
  History<formation::planning::PlanMessage> h;
  for (int round = 0; round < 3; ++round) h.put(plan(2, 5, round));
  // A faster neighbour has already published round 2: round 1 is still there.
  const auto* p = h.at_or_before(Stamp::of(5, 1));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->round, 1);
  EXPECT_TRUE(h.reached(Stamp::of(5, 2)));
  EXPECT_FALSE(h.reached(Stamp::of(6, 0)));
}

TEST(Mailbox, ALateNeighbourFallsBackToItsNewestOlderSample) {
  History<formation::planning::PlanMessage> h;
  h.put(plan(2, 4, 1));
  const auto* p = h.at_or_before(Stamp::of(5, 2));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->step, 4);
  EXPECT_EQ(h.at_or_before(Stamp::of(3, 0)), nullptr);
}

TEST(Mailbox, TheReportEndsItsStep) {
  History<formation::planning::PlanMessage> h;
  h.put(plan(2, 5, -1));  // round −1: after every exchange round of step 5
  h.put(plan(2, 5, 2));
  EXPECT_EQ(h.at_or_before(Stamp::of(5, 2))->round, 2);
  EXPECT_EQ(h.at_or_before(Stamp::of(6, 0))->round, -1);
}

TEST(Mailbox, OldStepsAreForgotten) {
  History<formation::planning::PlanMessage> h;
  for (int step = 0; step < 10; ++step) h.put(plan(2, step, 0));
  EXPECT_EQ(h.count_step(9), 1);
  EXPECT_EQ(h.count_step(2), 0);  // more than kSteps behind the newest
  EXPECT_EQ(h.at_or_before(Stamp::of(2, 0)), nullptr);
}

// A state up to a horizon old still couples a pair: under heavy loss a
// neighbour whose last five states were all lost is guarded from the
// newest one kept, not forgotten (plans and prices keep three steps).
TEST(Mailbox, StatesAreKeptForAHorizon) {
  EXPECT_EQ(formation::planning::state_steps(20), 21);
  EXPECT_EQ(formation::planning::state_steps(1), History<formation::planning::StateMessage>::kSteps);
  History<formation::planning::StateMessage> states(formation::planning::state_steps(20)), short_lived;
  for (int step = 0; step <= 30; ++step) {
    formation::planning::StateMessage st;
    st.id = 2;
    st.step = step;
    states.put(st);
    short_lived.put(st);
  }
  const auto lost_after_25 = [](const formation::planning::StateMessage& m) { return m.step <= 25; };
  const auto* kept = states.at_or_before(Stamp::of(30, 0), lost_after_25);
  ASSERT_NE(kept, nullptr);
  EXPECT_EQ(kept->step, 25);
  EXPECT_EQ(short_lived.at_or_before(Stamp::of(30, 0), lost_after_25), nullptr);
  EXPECT_EQ(states.at_or_before(Stamp::of(30, 0), [](const auto& m) { return m.step <= 8; }), nullptr)
      << "older than the horizon: gone";
}

TEST(Mailbox, AThreatRevisionCountsOnlyWhenComplete) {
  Mailbox box;
  msg::Command step0;
  step0.kind("step");
  step0.step(0);
  step0.threat_revision(0);
  box.put_command(step0);
  const auto soon = std::chrono::steady_clock::now() + std::chrono::milliseconds(10);
  EXPECT_FALSE(box.wait_for_step(0, soon)) << "step 0 needs revision 0 of the threat map";
  msg::Threat a, b;
  a.id("a");
  a.revision(0);
  a.map_size(2);
  a.order(0);
  b = a;
  b.id("b");
  b.order(1);
  box.put_threat(a, formation::model::Threat{});
  EXPECT_FALSE(box.threats_if_changed()) << "half a map is not a map";
  box.put_threat(a, formation::model::Threat{});
  EXPECT_FALSE(box.threats_if_changed()) << "one slot twice is still half a map";
  box.put_threat(b, formation::model::Threat{});
  EXPECT_TRUE(box.wait_for_step(0, std::chrono::steady_clock::now() + std::chrono::milliseconds(10)));
  const auto map = box.threats_if_changed();
  ASSERT_TRUE(map);
  EXPECT_EQ(map->size(), 2u);
  EXPECT_FALSE(box.threats_if_changed());  // reported once
}

// The topic's instances are the map's slots: a smaller revision reuses them
// with other threats, and the slots past its size are passed over.
TEST(Mailbox, ASlotHoldsItsNewestRevisionsThreat) {
  Mailbox box;
  const auto sample = [](const char* id, int order, int revision, int size) {
    msg::Threat t;
    t.id(id);
    t.order(order);
    t.revision(revision);
    t.map_size(size);
    return t;
  };
  const auto threat = [](const char* id) {
    formation::model::Threat t;
    t.id = id;
    return t;
  };
  box.put_threat(sample("a", 0, 0, 2), threat("a"));
  box.put_threat(sample("b", 1, 0, 2), threat("b"));
  ASSERT_TRUE(box.threats_if_changed());
  box.put_threat(sample("c", 0, 1, 1), threat("c"));  // "a" and "b" left the map, "c" came
  const auto map = box.threats_if_changed();
  ASSERT_TRUE(map);
  ASSERT_EQ(map->size(), 1u);
  EXPECT_EQ(map->front().id, "c");
}

TEST(Mailbox, CommandsComeDueAtTheirStep) {
  Mailbox box;
  msg::Command kill;
  kill.kind("kill");
  kill.step(7);
  kill.uavs({3});
  box.put_command(kill);
  EXPECT_TRUE(box.take_commands(6).empty());
  const auto due = box.take_commands(7);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].kind, formation::dds::CommandKind::kKill);
  EXPECT_EQ(due[0].uavs, std::vector<int>{3});
  EXPECT_TRUE(box.take_commands(8).empty());
}

// A resumed station's "replay": taken at once, whatever the step, and
// never among the commands due at a step; a malformed one is refused.
TEST(Mailbox, AReplayIsTakenAtOnceAndAMalformedOneRefused) {
  Mailbox box;
  msg::Command replay;
  replay.kind("replay");
  replay.step(40);
  box.put_command(replay);
  replay.step(72);
  box.put_command(replay);
  EXPECT_TRUE(box.take_commands(100).empty());
  EXPECT_EQ(box.take_replays(), (std::vector<int>{40, 72}));
  EXPECT_TRUE(box.take_replays().empty());
  msg::Command bad = replay;
  bad.step(-1);
  box.put_command(bad);
  bad.step(3);
  bad.uavs({2});
  box.put_command(bad);
  EXPECT_TRUE(box.take_replays().empty());
  EXPECT_EQ(box.refused_commands(), 2u);
}

}  // namespace

namespace {

// Every threat the scenario parser accepts crosses the wire and is accepted
// on arrival: the two rule sets must not drift (a refused sample leaves the
// agents waiting for a threat-map revision that never completes).
TEST(ThreatSamples, WhatTheParserAcceptsTheAgentsAccept) {
  const formation::model::Threat tall = formation::model::parse_threat(
      "{id: massif, type: mountain, center: [0, 0], radius: 3000, sides: 7, height: 4800}", "test");
  const auto back = formation::dds::from_msg(formation::dds::to_msg(tall, 0.0, 0, 1, 1));
  ASSERT_TRUE(back.threat) << back.error;
  EXPECT_DOUBLE_EQ(back.threat->height, 4800);
}

}  // namespace
