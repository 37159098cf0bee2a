#include "formation/sim/memory_exchange.h"

#include <utility>

namespace formation::sim {

using planning::Awaited;
using mission::Channel;
using planning::PlanMessage;
using planning::PriceMessage;
using planning::RoundInputs;
using planning::StateMessage;


// One UAV's side of the network: what it sends waits in its outbox until
// the network delivers; what it looks up is what was delivered.
class MemoryPort final : public Exchange {
 public:
  MemoryPort(const MemoryNetwork& network, int self) : network_(network), self_(self) {}

  // A sample reaches this UAV if it was addressed to it and the radio kept it.
  auto kept(int sender, Channel channel, const Keep& keep) const {
    return [this, sender, channel, &keep](const auto& a) {
      return a.for_(self_) && keep(sender, channel, stamp_of(a.message));
    };
  }


  void send_state(const StateMessage& state, const model::Control&, const std::optional<std::set<int>>& to) override {
    states_.push_back({state, to});
  }
  void send_round(const PlanMessage& plan, const PriceMessage& prices, const std::vector<int>& to) override {
    std::set<int> receivers(to.begin(), to.end());
    plans_.push_back({plan, receivers});
    prices_.push_back({prices, std::move(receivers)});
  }
  void await(Awaited, Stamp, const std::set<int>&) override {}

  std::map<int, StateMessage> states(Stamp at, const Keep& keep) override {
    std::map<int, StateMessage> out;
    for (const auto& [sender, sent] : network_.sent_) {
      if (sender == self_) continue;
      if (const auto* st = sent.states.at_or_before(at, kept(sender, Channel::kState, keep))) out[sender] = st->message;
    }
    return out;
  }
  std::map<int, RoundInputs> rounds(const std::set<int>& from, Stamp at, const Keep& keep) override {
    std::map<int, RoundInputs> out;
    for (int sender : from) {
      const auto it = network_.sent_.find(sender);
      if (it == network_.sent_.end()) continue;
      RoundInputs in;
      if (const auto* p = it->second.plans.at_or_before(at, kept(sender, Channel::kRound, keep))) in.plan = p->message;
      if (const auto* p = it->second.prices.at_or_before(at, kept(sender, Channel::kRound, keep)))
        in.prices = p->message;
      if (in.plan || in.prices) out[sender] = std::move(in);
    }
    return out;
  }

  // Moves the outbox into the network's histories.
  void flush(MemoryNetwork::Sent& sent) {
    for (auto& s : states_) sent.states.put(std::move(s));
    for (auto& p : plans_) sent.plans.put(std::move(p));
    for (auto& p : prices_) sent.prices.put(std::move(p));
    states_.clear();
    plans_.clear();
    prices_.clear();
  }


 private:
  const MemoryNetwork& network_;
  int self_;
  std::vector<Addressed<StateMessage>> states_;
  std::vector<Addressed<PlanMessage>> plans_;
  std::vector<Addressed<PriceMessage>> prices_;
};

MemoryNetwork::MemoryNetwork(int state_steps) : state_steps_(state_steps) {}
MemoryNetwork::~MemoryNetwork() = default;

Exchange& MemoryNetwork::port(int id) {
  auto& p = ports_[id];
  if (!p) p = std::make_unique<MemoryPort>(*this, id);
  return *p;
}

void MemoryNetwork::deliver() {
  for (auto& [id, port] : ports_) port->flush(sent_.try_emplace(id, state_steps_).first->second);
}

}  // namespace formation::sim
