#include "shared_inbox.h"

#include <algorithm>

#include "formation/dds/conversions.h"

namespace formation::agent {

SharedInbox::SharedInbox(dds::Node& node, const model::Scenario& scenario, const std::vector<int>& hosted)
    : node_(node), s_(scenario), hosted_(hosted.begin(), hosted.end()) {}

void SharedInbox::open() {
  // Every UAV's samples, a hosted agent's own among them for the others it
  // shares the process with (its own samples are never handed back to it).
  // The reader takes each only from a writer that speaks for its UAV.
  states_ = node_.reader(dds::peer_state_topic(), [this](const msg::UavState& m) { deliver_state(m); },
                         dds::addressed_to(hosted_));
  rounds_ = node_.reader(dds::peer_round_topic(), [this](const msg::RoundData& m) { deliver_round(m); },
                         dds::addressed_to(hosted_));
}

std::vector<int> SharedInbox::named(int sender, const std::string& recipients) const {
  std::vector<int> out;
  for (int id : hosted_)
    if (id != sender && (recipients == "*" || recipients.find(std::string(",").append(std::to_string(id)).append(",")) != std::string::npos))
      out.push_back(id);
  return out;
}

void SharedInbox::refuse(const std::vector<int>& to) {
  for (int id : to) boxes_.at(id)->refuse();
}

void SharedInbox::deliver_state(const msg::UavState& m) {
  const int sender = m.id();
  const std::vector<int> to = named(sender, m.recipients().to_string());
  if (to.empty()) return;
  // A UAV the scenario does not have is no neighbour (its writer may speak for it).
  if (s_.uav_index(sender) < 0 || !dds::check_uav_state(m, sender).empty()) return refuse(to);
  const planning::StateMessage state = dds::from_msg(m);
  for (int id : to) boxes_.at(id)->put_state(state);
}

void SharedInbox::deliver_round(const msg::RoundData& m) {
  const int sender = m.id();
  const std::vector<int> to = named(sender, m.recipients().to_string());
  if (to.empty()) return;
  if (s_.uav_index(sender) < 0 || !dds::check_round(m, sender, s_.time.horizon).empty()) return refuse(to);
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
  if (!states_ || !rounds_) return {};
  return dds::writers_of_both(*states_, *rounds_, sender);
}

}  // namespace formation::agent
