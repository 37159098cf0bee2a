// The readers one process shares among the agents it hosts (SharedInbox,
// uav_agent --ids), on the real transport: a sample reaches the mailbox of
// every hosted agent it names and of no other, never the sender's own,
// with only the receiver's couplings' prices; a participant that hosts no
// named agent does not take it (the recipients filter takes a list of ids);
// a sample is taken only from a writer that speaks for the UAV it names.
#include "shared_inbox.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "formation/dds/conversions.h"
#include "formation/dds/qos_file.h"
#include "eventually.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"

namespace {

namespace dds = formation::dds;
namespace msg = formation::msg;
namespace planning = formation::planning;
using formation::agent::Mailbox;
using formation::agent::SharedInbox;
using namespace std::chrono_literals;

// What a mailbox holds from `sender` at (step, round): the plan, and the
// couplings of the prices.
struct Held {
  bool plan = false;
  std::vector<int> priced;  // the `other` of each coupling price
  bool state = false;
};
Held held(Mailbox& box, int sender, int step, int round) {
  Held h;
  box.with_heard([&](const std::map<int, formation::agent::Heard>& heard) {
    const auto it = heard.find(sender);
    if (it == heard.end()) return 0;
    const auto at = planning::Stamp::of(step, round);
    const auto* p = it->second.plans.at_or_before(at);
    h.plan = p && p->step == step && p->round == round;
    if (const auto* c = it->second.prices.at_or_before(at); c && c->step == step)
      for (const auto& cp : c->couplings) h.priced.push_back(cp.other);
    const auto* s = it->second.states.at_or_before(at);
    h.state = s && s->step == step && s->round == round;
    return 0;
  });
  return h;
}

msg::RoundData round(int from, int step, int r, int horizon, const std::string& recipients, std::vector<int> priced) {
  planning::PlanMessage plan;
  plan.id = from;
  plan.step = step;
  plan.round = r;
  plan.positions.assign(horizon, Eigen::Vector3d(100.0 * from, 0, 1000));
  planning::PriceMessage prices;
  prices.id = from;
  prices.step = step;
  prices.round = r;
  for (int other : priced) {
    planning::CouplingPrice c;
    c.other = other;
    c.kind = planning::CouplingKind::kCollision;
    c.price.assign(horizon, 1.0);
    c.share.assign(horizon, 0.5);
    prices.couplings.push_back(c);
  }
  return dds::round_sample(plan, prices, recipients);
}

TEST(SharedInbox, EachHostedAgentGetsWhatNamesItAndNeverItsOwn) {
  formation::model::GeneratorOptions options;
  options.uavs = 6;
  const formation::model::Scenario s =
      formation::model::parse_scenario(formation::model::generate_scenario_yaml(options), "generated-6");
  const int K = s.time.horizon;
  const int domain = 81 + static_cast<int>(::getpid() % 20);
  const dds::MissionId mission = dds::mission_of_text("shared-inbox-test " + std::to_string(::getpid()));
  Mailbox box2, box3, box5;
  {
    dds::Node sender("uav1", dds::default_qos_file(), domain, mission);
    dds::Node host("uavs2,3", dds::default_qos_file(), domain, mission);
    dds::Node other("uav5", dds::default_qos_file(), domain, mission);
    SharedInbox inbox(host, s, {2, 3});
    inbox.attach(2, box2);
    inbox.attach(3, box3);
    inbox.open();
    SharedInbox lone(other, s, {5, 6});  // a process hosting 5 and 6
    lone.attach(5, box5);
    Mailbox box6;
    lone.attach(6, box6);
    lone.open();
    auto from1 = sender.writer(dds::round_topic(1));
    auto from2 = host.writer(dds::round_topic(2));
    // writers_of: the participants that write both of a UAV's streams.
    ASSERT_FALSE(eventually([&] { return !inbox.writers_of(1).empty() || !lone.writers_of(1).empty(); }, 2s))
        << "a participant writing UAV 1's rounds but not its state counted as UAV 1's";
    auto state1 = sender.writer(dds::state_topic(1));
    auto state2 = host.writer(dds::state_topic(2));
    ASSERT_TRUE(eventually([&] { return !inbox.writers_of(1).empty() && !lone.writers_of(1).empty(); }));
    EXPECT_EQ(inbox.writers_of(1).size(), 1u);
    ASSERT_TRUE(eventually([&] { return from1->matched() >= 2 && from2->matched() >= 2; }));

    // For 2 only: 2 has it with its own coupling's price, 3 and 5 nothing.
    ASSERT_TRUE(from1->write(round(1, 0, 1, K, ",2,", {2, 3})));
    ASSERT_TRUE(eventually([&] { return held(box2, 1, 0, 1).plan; })) << box2.refused_samples() << " refused";
    EXPECT_EQ(held(box2, 1, 0, 1).priced, std::vector<int>{2});
    // For everyone: all three, each with its own price only.
    ASSERT_TRUE(from1->write(round(1, 0, 2, K, "*", {2, 3, 5})));
    ASSERT_TRUE(eventually([&] { return held(box3, 1, 0, 2).plan && held(box5, 1, 0, 2).plan; }));
    EXPECT_EQ(held(box3, 1, 0, 2).priced, std::vector<int>{3});
    EXPECT_EQ(held(box5, 1, 0, 2).priced, std::vector<int>{5});
    // From hosted UAV 2 to 2 and 3: 3 has it, 2 (the sender) never.
    ASSERT_TRUE(from2->write(round(2, 0, 1, K, ",2,3,", {3})));
    ASSERT_TRUE(eventually([&] { return held(box3, 2, 0, 1).plan; }));
    std::this_thread::sleep_for(200ms);
    EXPECT_FALSE(held(box2, 2, 0, 1).plan) << "an agent was handed its own round";
    EXPECT_FALSE(held(box3, 1, 0, 1).plan) << "UAV 3 was handed a round for UAV 2";
    EXPECT_FALSE(held(box5, 1, 0, 1).plan) << "a process hosting neither 2 nor 3 was handed a round for UAV 2";
    EXPECT_EQ(box5.refused_samples(), 0u);
    // Who wrote it: a writer that speaks for UAV 4 writes a round that says
    // it is UAV 1's. The reader refuses it, the node counts it, no mailbox
    // has it; UAV 4's own round from the same writer is handed on.
    auto as4 = sender.writer(dds::round_topic(4));
    ASSERT_TRUE(eventually([&] { return as4->matched() >= 2; }));
    ASSERT_TRUE(as4->write(round(1, 0, 4, K, ",2,", {2})));
    ASSERT_TRUE(as4->write(round(4, 0, 4, K, ",2,", {2})));
    ASSERT_TRUE(eventually([&] { return held(box2, 4, 0, 4).plan; }));
    EXPECT_FALSE(held(box2, 1, 0, 4).plan) << "a round UAV 4's writer said was UAV 1's was taken as UAV 1's";
    EXPECT_EQ(host.misattributed_samples(), 1u);
    EXPECT_EQ(box2.refused_samples(), 0u);
    // A stream writer speaks for one UAV: none is made without.
    EXPECT_THROW(sender.writer(dds::state_topic()), dds::DdsError);
    // A malformed round for 2 and 3 is refused once per named agent.
    msg::RoundData bad = round(1, 0, 3, K, ",2,3,", {});
    bad.plan().positions().resize(1);
    ASSERT_TRUE(from1->write(bad));
    ASSERT_TRUE(eventually([&] { return box2.refused_samples() == 1 && box3.refused_samples() == 1; }));
    EXPECT_FALSE(held(box2, 1, 0, 3).plan);
    // Every check is done. Three participants of one process leaving at
    // once can meet Fast DDS 2.9.1's teardown deadlock (about one run in
    // ten under a loaded ctest -j4; docs/deployment.md, "Shutdown"), whose
    // watchdog ends the process: then with this test's verdict, not a
    // failure of its own. The binary holds this one test.
    dds::exit_code_if_leaving_hangs(::testing::Test::HasFailure() ? 1 : 0);
  }  // the nodes go before the mailboxes, whose callbacks they call
}

}  // namespace
