// The round protocol of one step (step_runner.h), watched at its transport
// (the swarm's in-memory one, wrapped): what goes out, to whom, and what is
// waited for, in which order.
#include "formation/planning/step_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "formation/sim/memory_exchange.h"
#include "paper_scenario.h"

namespace formation::planning {
namespace {

// The in-memory port of one UAV, with every call it gets written down.
class RecordingExchange final : public Exchange {
 public:
  explicit RecordingExchange(Exchange& inner) : inner_(inner) {}
  std::vector<std::string> calls;
  std::function<void(const StateMessage&)> on_state;

  void send_state(const StateMessage& state, const model::Control& applied,
                  const std::optional<std::set<int>>& to) override {
    calls.push_back("state " + std::to_string(state.step) + "," + std::to_string(state.round) +
                    (to ? " to " + std::to_string(to->size()) : " to all"));
    if (on_state) on_state(state);
    inner_.send_state(state, applied, to);
  }
  void send_round(const PlanMessage& plan, const PriceMessage& prices, const std::vector<int>& to) override {
    calls.push_back("round " + std::to_string(plan.step) + "," + std::to_string(plan.round) + " to " +
                    std::to_string(to.size()) + (plan.last ? " last" : ""));
    inner_.send_round(plan, prices, to);
  }
  void await(Awaited what, Stamp at, const std::set<int>& from) override {
    calls.push_back(std::string(what == Awaited::kStates ? "await states " : "await rounds ") +
                    std::to_string(at.step) + "," + std::to_string(at.round));
    inner_.await(what, at, from);
  }
  std::map<int, StateMessage> states(Stamp at, const Keep& keep) override { return inner_.states(at, keep); }
  std::map<int, RoundInputs> rounds(const std::set<int>& from, Stamp at, const Keep& keep) override {
    return inner_.rounds(from, at, keep);
  }

 private:
  Exchange& inner_;
};

// Six planners of the paper mission, each with its runner, over one network.
struct Formation {
  explicit Formation(const model::Scenario& s) : scenario(s), radio(s.safety.comm_range) {
    PlannerSettings settings;
    settings.solver = solver_settings_for(s);
    for (const auto& uav : s.uavs) {
      planners.push_back(std::make_unique<LocalPlanner>(s, uav.id, settings));
      ports.push_back(std::make_unique<RecordingExchange>(network.port(uav.id)));
      runners.push_back(std::make_unique<StepRunner>(*planners.back(), *ports.back(), radio));
    }
  }
  // One step, every runner a phase at a time, delivering between phases.
  int step(int k, int rounds) { return step(k, RoundLimits::fixed(rounds)); }
  int step(int k, RoundLimits limits) {
    for (auto& r : runners) r->start(k, limits);
    int phases = 0;
    for (bool more = true; more;) {
      more = false;
      for (auto& r : runners) more = r->advance() || more;
      network.deliver();
      ++phases;
    }
    return phases;
  }
  model::Scenario scenario;
  mission::Radio radio;
  sim::MemoryNetwork network;
  std::vector<std::unique_ptr<LocalPlanner>> planners;
  std::vector<std::unique_ptr<RecordingExchange>> ports;
  std::vector<std::unique_ptr<StepRunner>> runners;
};

TEST(StepRunner, AStepIsOpenBeginEachRoundAndFly) {
  Formation f(fixtures::paper());
  EXPECT_EQ(f.step(0, 3), 3 + 3);
  for (const auto& r : f.runners) {
    EXPECT_EQ(r->phase(), StepRunner::Phase::kDone);
    EXPECT_EQ(r->round(), 3);
    EXPECT_EQ(r->report().rounds.size(), 3u);
    EXPECT_TRUE(r->report().flown);
  }
}

TEST(StepRunner, SendsAndAwaitsInTheProtocolsOrder) {
  Formation f(fixtures::paper());
  f.step(0, 3);
  const int n = static_cast<int>(f.scenario.uavs.size());
  const std::string everyone = std::to_string(n - 1);
  // The paper formation is one radio neighbourhood: everyone is in state
  // scope, and every UAV's plans go to its coupled neighbours.
  const std::vector<std::string>& calls = f.ports[0]->calls;
  const int recipients = f.runners[0]->report().recipients;
  ASSERT_GT(recipients, 0);
  const std::string to = " to " + std::to_string(recipients);
  const std::vector<std::string> expected{
      "state 0,0 to " + everyone, "await states 0,0", "round 0,0" + to, "await rounds 0,0",
      "round 0,1" + to,           "await rounds 0,1", "round 0,2" + to, "await rounds 0,2",
      // Round 3 is the step's last: nobody reads it, it is not sent.
      "state 0,-1 to " + everyone};
  EXPECT_EQ(calls, expected);
}

TEST(StepRunner, TheReportThatEndsAStepCarriesThatStepsFigures) {
  Formation f(fixtures::paper());
  unsigned long long solved_at_report = 0;
  f.ports[2]->on_state = [&](const StateMessage& st) {
    if (st.round < 0) solved_at_report = f.runners[2]->telemetry().rounds_solved;
  };
  f.step(0, 3);
  EXPECT_EQ(solved_at_report, 3u);
  f.step(1, 2);
  EXPECT_EQ(solved_at_report, 5u);
  EXPECT_GT(f.runners[2]->telemetry().plan_s, 0.0);
}

TEST(StepRunner, TheStudyCanReadTheLastRound) {
  Formation f(fixtures::paper());
  for (auto& r : f.runners) r->start(0, RoundLimits::fixed(2), /*send_last=*/true);
  for (bool more = true; more;) {
    more = false;
    for (auto& r : f.runners) more = r->advance() || more;
    f.network.deliver();
  }
  int rounds_sent = 0;
  for (const auto& c : f.ports[1]->calls) rounds_sent += c.rfind("round ", 0) == 0;
  EXPECT_EQ(rounds_sent, 3) << "round 0, 1 and the last, 2";
}

TEST(StepRunner, CoastingFliesThePlanAndSendsNothing) {
  Formation f(fixtures::paper());
  f.step(0, 3);
  const auto before = f.planners[0]->state().position();
  const size_t calls = f.ports[0]->calls.size();
  f.runners[0]->coast(1);
  EXPECT_EQ(f.ports[0]->calls.size(), calls);
  EXPECT_GT((f.planners[0]->state().position() - before).norm(), 1.0);
}

TEST(StepRunner, AKilledUavsStateIsNotHeard) {
  model::Scenario s = fixtures::paper();
  Formation f(s);
  f.step(0, 1);
  f.radio.kill(s.uavs[3].id);
  f.runners.erase(f.runners.begin() + 3);
  f.step(1, 1);
  for (const auto& r : f.runners) EXPECT_EQ(r->report().heard.count(s.uavs[3].id), 0u);
  EXPECT_EQ(f.runners[0]->state_scope(2).count(s.uavs[3].id), 0u);
}

// Rounds that stop on a residual: every UAV plans between the limits, one
// that ends before the cap sends its last round marked last and awaits
// nothing after it, and its neighbours' later rounds take that plan as
// exact (neither stale nor guarded).
TEST(StepRunner, RoundsThatStopOnAResidualEndWithALastRoundTheNeighboursTakeAsExact) {
  Formation f(fixtures::paper());
  const RoundLimits limits = RoundLimits::settling(1, 10);
  int ended_early = 0;
  for (int k = 0; k < 12; ++k) {
    for (auto& p : f.ports) p->calls.clear();
    f.step(k, limits);
    for (size_t i = 0; i < f.runners.size(); ++i) {
      const StepRunner& r = *f.runners[i];
      ASSERT_GE(r.round(), limits.min);
      ASSERT_LE(r.round(), limits.max);
      const std::vector<std::string>& calls = f.ports[i]->calls;
      const std::string last_round = "round " + std::to_string(k) + "," + std::to_string(r.round());
      const auto sent = std::find_if(calls.begin(), calls.end(),
                                     [&](const std::string& c) { return c.rfind(last_round, 0) == 0; });
      if (r.round() < limits.max) {
        ++ended_early;
        // It settled, and so did every neighbour it reads.
        EXPECT_TRUE(r.report().rounds.back().settled);
        ASSERT_NE(sent, calls.end()) << "UAV " << i << " step " << k;
        EXPECT_NE(sent->find(" last"), std::string::npos) << *sent;
        EXPECT_EQ(std::next(sent)->rfind("state " + std::to_string(k) + ",-1", 0), 0u) << "nothing awaited after it";
      } else {
        EXPECT_EQ(sent, calls.end()) << "round " << limits.max << " is everyone's last: not sent";
      }
      // Whoever planned on after a neighbour's last round used it as exact.
      for (size_t j = 0; j < f.runners.size(); ++j) {
        const int ended = f.runners[j]->round();
        const int id = f.planners[j]->id();
        if (j == i || ended >= r.round() || !f.planners[i]->awaited().count(id)) continue;
        for (int round = ended + 2; round <= r.round(); ++round)
          EXPECT_EQ(r.report().rounds[round - 1].guarded, 0) << "step " << k << " round " << round;
      }
    }
  }
  EXPECT_GT(ended_early, 0) << "some step of the paper mission settles before the cap";
}

TEST(StepRunner, FixedRoundsNeverMarkALastRound) {
  Formation f(fixtures::paper());
  f.step(0, 3);
  f.step(1, 3);
  for (const auto& p : f.ports)
    for (const auto& c : p->calls) EXPECT_EQ(c.find(" last"), std::string::npos) << c;
}

}  // namespace
}  // namespace formation::planning
