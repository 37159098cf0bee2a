// The in-memory transport the swarm runs the step protocol over
// (sim/memory_exchange.h): delivery between phases, addressing, and the
// radio's losses replaced by older samples.
#include "formation/sim/memory_exchange.h"

#include <gtest/gtest.h>

namespace formation::sim {
namespace {

using mission::Channel;
using planning::PlanMessage;
using planning::PriceMessage;
using planning::StateMessage;

StateMessage state(int id, int step, int round) {
  StateMessage m;
  m.id = id;
  m.step = step;
  m.round = round;
  return m;
}

const Exchange::Keep kKeepAll = [](int, Channel, Stamp) { return true; };

TEST(MemoryNetwork, NothingArrivesBeforeTheNetworkDelivers) {
  MemoryNetwork net;
  Exchange& a = net.port(1);
  Exchange& b = net.port(2);
  a.send_state(state(1, 0, 0), model::Control{}, std::nullopt);
  EXPECT_TRUE(b.states(Stamp::of(0, 0), kKeepAll).empty());
  net.deliver();
  const auto got = b.states(Stamp::of(0, 0), kKeepAll);
  ASSERT_EQ(got.count(1), 1u);
  EXPECT_EQ(got.at(1).step, 0);
  EXPECT_TRUE(a.states(Stamp::of(0, 0), kKeepAll).empty()) << "a sender does not hear itself";
}

TEST(MemoryNetwork, ASampleReachesOnlyTheUavsItIsAddressedTo) {
  MemoryNetwork net;
  net.port(3);
  net.port(1).send_state(state(1, 0, 0), model::Control{}, std::set<int>{2});
  PlanMessage plan;
  plan.id = 1;
  net.port(1).send_round(plan, PriceMessage{1, 0, 0, 0, {}}, {3});
  net.deliver();
  EXPECT_EQ(net.port(2).states(Stamp::of(0, 0), kKeepAll).count(1), 1u);
  EXPECT_EQ(net.port(3).states(Stamp::of(0, 0), kKeepAll).count(1), 0u);
  EXPECT_TRUE(net.port(2).rounds({1}, Stamp::of(0, 0), kKeepAll).empty());
  EXPECT_EQ(net.port(3).rounds({1}, Stamp::of(0, 0), kKeepAll).count(1), 1u);
}

TEST(MemoryNetwork, ASampleTheRadioLosesIsReplacedByTheNewestOlderOne) {
  MemoryNetwork net;
  net.port(1).send_state(state(1, 4, -1), model::Control{}, std::nullopt);
  net.port(1).send_state(state(1, 5, 0), model::Control{}, std::nullopt);
  net.deliver();
  const Exchange::Keep lose_round_0 = [](int, Channel, Stamp at) { return at.round != 0; };
  const auto got = net.port(2).states(Stamp::of(5, 0), lose_round_0);
  ASSERT_EQ(got.count(1), 1u);
  EXPECT_EQ(got.at(1).step, 4);
  EXPECT_EQ(got.at(1).round, -1);
}

}  // namespace
}  // namespace formation::sim
