#include "shared_inbox.h"

#include <algorithm>

#include "formation/dds/conversions.h"

namespace formation::agent {

SharedInbox::SharedInbox(dds::Node& node, const model::Scenario& scenario, const std::vector<int>& hosted)
    : node_(node), s_(scenario), hosted_(hosted.begin(), hosted.end()) {}

void SharedInbox::open() {
  // Every UAV's topics: a hosted agent's own is read for the others it
  // shares the process with (its own samples are never handed back to it).
  for (const auto& uav : s_.uavs) {
    const int sender = uav.id;
    std::set<int> readers = hosted_;
    readers.erase(sender);
    if (readers.empty()) continue;
    state_from_[sender] = node_.reader(
        dds::state_topic(sender), [this, sender](const msg::UavState& m) { deliver_state(sender, m); },
        dds::addressed_to(readers));
    round_from_[sender] = node_.reader(
        dds::round_topic(sender), [this, sender](const msg::RoundData& m) { deliver_round(sender, m); },
        dds::addressed_to(readers));
  }
}

std::vector<int> SharedInbox::named(int sender, const std::string& recipients) const {
  std::vector<int> out;
  for (int id : hosted_)
    if (id != sender && (recipients == "*" || recipients.find(std::string(",").append(std::to_string(id)).append(",")) != std::string::npos))
      out.push_back(id);
  return out;
}

void SharedInbox::deliver_state(int sender, const msg::UavState& m) {
  const std::vector<int> to = named(sender, m.recipients().to_string());
  if (to.empty()) return;
  if (!dds::check_uav_state(m, sender).empty()) {
    for (int id : to) boxes_.at(id)->refuse();
    return;
  }
  const planning::StateMessage state = dds::from_msg(m);
  for (int id : to) boxes_.at(id)->put_state(state);
}

void SharedInbox::deliver_round(int sender, const msg::RoundData& m) {
  const std::vector<int> to = named(sender, m.recipients().to_string());
  if (to.empty()) return;
  if (!dds::check_round(m, sender, s_.time.horizon).empty()) {
    for (int id : to) boxes_.at(id)->refuse();
    return;
  }
  // check_round decoded both halves: the prices are known to decode.
  const planning::PlanMessage plan = dds::from_msg(m.plan());
  const planning::PriceMessage all = *dds::from_msg(m.prices()).prices;
  for (int id : to) {
    // Only the prices of this agent's couplings with the sender.
    planning::PriceMessage prices = all;
    std::erase_if(prices.couplings, [id](const planning::CouplingPrice& c) { return c.other != id; });
    boxes_.at(id)->put_round(plan, prices);
  }
}

std::set<dds::ParticipantKey> SharedInbox::writers_of(int sender) const {
  const auto s = state_from_.find(sender);
  const auto r = round_from_.find(sender);
  if (s == state_from_.end() || r == round_from_.end()) return {};
  return dds::writers_of_both(*s->second, *r->second);
}

}  // namespace formation::agent
