#pragma once
// The in-process transport (exchange.h): every sample a UAV sends is held
// in its sender's history (history.h) with the UAVs it is addressed to, and
// becomes visible to them when the network delivers, between two phases of
// a step (step_runner.h). Within a phase nothing changes under a reader, so
// the UAVs of a phase can be planned on several threads. A wait never
// blocks: what was sent before the last delivery has arrived.

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "formation/planning/exchange.h"
#include "formation/planning/history.h"

namespace formation::sim {

using planning::Exchange;
using planning::Stamp;


// A sample and the UAVs it is addressed to (none: everyone).
template <class M>
struct Addressed {
  M message;
  std::optional<std::set<int>> to;
  bool for_(int receiver) const { return !to || to->count(receiver) > 0; }
};
template <class M>
Stamp stamp_of(const Addressed<M>& a) {
  return stamp_of(a.message);
}

class MemoryPort;

class MemoryNetwork {
 public:
  // `state_steps`: how many steps of each sender's states are kept
  // (planning::state_steps of the horizon).
  explicit MemoryNetwork(int state_steps = planning::History<planning::StateMessage>::kSteps);
  ~MemoryNetwork();
  MemoryNetwork(const MemoryNetwork&) = delete;
  MemoryNetwork& operator=(const MemoryNetwork&) = delete;

  // The exchange of UAV `id`; made on first use, valid while the network is.
  Exchange& port(int id);
  // Everything sent since the last delivery reaches its receivers.
  void deliver();

 private:
  friend class MemoryPort;
  struct Sent {
    explicit Sent(int state_steps) : states(state_steps) {}
    planning::History<Addressed<planning::StateMessage>> states;
    planning::History<Addressed<planning::PlanMessage>> plans;
    planning::History<Addressed<planning::PriceMessage>> prices;
  };
  int state_steps_;
  std::map<int, Sent> sent_;  // by sender, delivered
  std::map<int, std::unique_ptr<MemoryPort>> ports_;
};

}  // namespace formation::sim
