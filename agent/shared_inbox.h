#pragma once
// The state and round readers of the agents one process hosts: one reader
// of the UAVs' states and one of their rounds for the whole process
// (uav_agent --ids, or one agent), filtered to what names any hosted agent
// (Fast DDS applies the filter on arrival), each sample checked and decoded
// once and handed to the mailbox of every hosted agent it names (its own
// couplings' prices only).

#include <map>
#include <set>
#include <vector>

#include "formation.h"
#include "formation/dds/node.h"
#include "formation/model/scenario.h"
#include "mailbox.h"

namespace formation::agent {

class SharedInbox {
 public:
  SharedInbox(dds::Node& node, const model::Scenario& scenario, const std::vector<int>& hosted);
  // Each hosted agent's mailbox, before open(). Mailboxes outlive the node.
  void attach(int id, Mailbox& mail) { boxes_[id] = &mail; }
  // Makes the readers, once every hosted agent is attached.
  void open();
  // The participants whose writers of `sender`'s state and rounds the
  // readers matched (both streams).
  std::set<dds::ParticipantKey> writers_of(int sender) const;

 private:
  void deliver_state(const msg::UavState& m);
  void deliver_round(const msg::RoundData& m);
  // The hosted agents other than `sender` that a sample's recipients name.
  std::vector<int> named(int sender, const std::string& recipients) const;
  // Counts a sample refused by every hosted agent it names.
  void refuse(const std::vector<int>& to);

  dds::Node& node_;
  const model::Scenario& s_;
  std::set<int> hosted_;
  std::map<int, Mailbox*> boxes_;
  dds::Reader<msg::UavState>* states_ = nullptr;
  dds::Reader<msg::RoundData>* rounds_ = nullptr;
};

}  // namespace formation::agent
