#pragma once
// What one UAV's step needs of a transport (step_runner.h): send its own
// messages, look up the neighbours' newest ones, wait for a round. The DDS
// agent implements it over Fast DDS (agent/dds_exchange.h), the in-process
// swarm in memory (memory_exchange.h). Messages cross this interface
// decoded and checked: a transport checks a sample once, where it arrives,
// and hands the planner only what passed.

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "formation/model/vehicle.h"
#include "formation/planning/history.h"
#include "formation/planning/messages.h"
#include "formation/mission/radio.h"

namespace formation::planning {

// A neighbour's plan and prices of a round, as the transport holds them.
struct RoundInputs {
  std::optional<PlanMessage> plan;
  std::optional<PriceMessage> prices;
};

// What a receiver waits for at a stamp: a state (round 0), or a plan and
// its prices.
enum class Awaited { kStates, kPlansAndPrices };

class Exchange {
 public:
  virtual ~Exchange() = default;

  // Whether the receiver keeps `sender`'s sample of `at` on `channel`: the
  // radio's loss model (radio.h). A sample it does not keep is passed over
  // for the newest older one.
  using Keep = std::function<bool(int sender, mission::Channel channel, Stamp at)>;

  // This UAV's state to the UAVs in `to`: round 0 of a step, the hello
  // (step −1), or the report that ends a step (round −1) with the control
  // flown over it. No `to`: every UAV.
  virtual void send_state(const StateMessage& state, const model::Control& applied,
                          const std::optional<std::set<int>>& to) = 0;
  // This UAV's plan and prices of one round, to the UAVs in `to`.
  virtual void send_round(const PlanMessage& plan, const PriceMessage& prices, const std::vector<int>& to) = 0;
  // Returns once every UAV in `from` has sent what `what` names of `at`, or
  // once the transport gives up on them (its round deadline); what is still
  // missing is then looked up as older data.
  virtual void await(Awaited what, Stamp at, const std::set<int>& from) = 0;
  // The newest state of every sender at or before `at` that `keep` keeps.
  virtual std::map<int, StateMessage> states(Stamp at, const Keep& keep) = 0;
  // The newest plan and the newest prices of each UAV of `from` at or
  // before `at` that `keep` keeps (a sender with neither is left out).
  virtual std::map<int, RoundInputs> rounds(const std::set<int>& from, Stamp at, const Keep& keep) = 0;
};

}  // namespace formation::planning
