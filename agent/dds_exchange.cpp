#include "dds_exchange.h"

#include <algorithm>

#include "formation/dds/conversions.h"

namespace formation::agent {

DdsExchange::DdsExchange(dds::Node& node, Mailbox& mail, const model::Scenario& scenario, int self,
                         Deadline deadline, Clock::duration silence, SharedInbox& inbox)
    : mail_(mail), s_(scenario), self_(self), deadline_(std::move(deadline)), silence_(silence), inbox_(&inbox) {
  state_w_ = node.writer(dds::state_topic(self));
  // Plans and prices of a round in one sample on the round stream, naming
  // its receivers (neighbour-only delivery).
  round_w_ = node.writer(dds::round_topic(self));
  inbox_->attach(self, mail_);
}

template <class W, class S>
void DdsExchange::write(W& writer, const S& sample) {
  const auto t0 = Clock::now();
  if (writer->write(sample)) ++sent_;
  publish_s_ += seconds_since(t0);
}

void DdsExchange::send_state(const planning::StateMessage& state, const model::Control& applied,
                             const std::optional<std::set<int>>& to) {
  if (state.step >= 0 && state.round == 0) step_opened_ = Clock::now();
  msg::UavState m = dds::to_msg(state);
  m.recipients(dds::recipients_text(to));
  m.sim_time(std::max(0, state.step) * s_.time.dt);
  // The report (round −1) carries the control applied over the step.
  if (state.round < 0) m.speed(applied.v);
  m.omega(applied.omega);
  m.vz(applied.vz);
  m.sent(sent_ + 1);
  if (decorate_) decorate_(m);
  write(state_w_, m);
  if (state.round < 0 && state.step >= 0) reports_[state.step] = m;
}

int DdsExchange::send_reports_again(int first) {
  int sent = 0;
  for (auto it = reports_.lower_bound(first); it != reports_.end() && it->first < first + dds::kReplayWindow; ++it, ++sent) {
    // For the station alone: the recipients filter keeps it from the
    // neighbours, which flew past that step long ago.
    msg::UavState again = it->second;
    again.recipients(dds::recipients_text(std::set<int>{}));
    write(state_w_, again);
  }
  return sent;
}

void DdsExchange::send_round(const planning::PlanMessage& plan, const planning::PriceMessage& prices,
                             const std::vector<int>& to) {
  // One sample for every receiver, with the prices of all this UAV's
  // couplings (each receiver reads its own). None when nobody is to get it.
  std::set<int> receivers;
  for (int receiver : to)
    if (receiver != self_ && s_.uav_index(receiver) >= 0) receivers.insert(receiver);
  if (receivers.empty()) return;
  write(round_w_, dds::round_sample(plan, prices, dds::recipients_text(receivers)));
}

bool DdsExchange::delivered(const std::map<int, Heard>& heard, int id, planning::Awaited what,
                            planning::Stamp at) const {
  const auto it = heard.find(id);
  if (it == heard.end()) return false;
  const Heard& h = it->second;
  if (what == planning::Awaited::kStates) return h.states.reached(at);
  if (h.plans.reached(at) && h.prices.reached(at)) return true;
  // A sender's last round of the step stands for its later ones: it sends
  // no more of them (planning/round_residual.h).
  const planning::PlanMessage* p = h.plans.at_or_before(at);
  return p && p->last && p->step == at.step;
}

// A UAV is silent when none of its own samples arrived for the silence
// time, counted from its last sample or the start of this step, whichever
// is later (after a pause of the whole formation nobody is silent yet).
// Judged from its samples, not from DDS writer liveliness: another
// participant's writer on its topic must not keep it alive.
bool DdsExchange::silent_in(const std::map<int, Heard>& heard, int id) const {
  const auto it = heard.find(id);
  if (it == heard.end()) return false;
  return Clock::now() - std::max(it->second.received, step_opened_) > silence_;
}

void DdsExchange::await(planning::Awaited what, planning::Stamp at, const std::set<int>& from) {
  const auto t0 = Clock::now();
  const Clock::time_point deadline = deadline_(at.step, at.round);
  // A late UAV is not waited for again until it has caught up (reported
  // the previous step), so a paused or slow agent costs the others one
  // round deadline, not one per round.
  mail_.with_heard([&](const std::map<int, Heard>& heard) {
    for (auto it = late_.begin(); it != late_.end();) {
      const auto h = heard.find(*it);
      const bool caught_up = h != heard.end() && h->second.states.reached(planning::Stamp::of(at.step - 1, -1));
      it = caught_up ? late_.erase(it) : std::next(it);
    }
    for (int id : from)
      if (!delivered(heard, id, what, at) && silent_in(heard, id)) late_.insert(id);
    return 0;
  });
  mail_.wait_until(deadline, [&](const std::map<int, Heard>& heard) {
    for (int id : from)
      if (!late_.count(id) && !delivered(heard, id, what, at)) return false;
    return true;
  });
  mail_.with_heard([&](const std::map<int, Heard>& heard) {
    for (int id : from)
      if (!delivered(heard, id, what, at)) late_.insert(id);
    return 0;
  });
  wait_s_ += seconds_since(t0);
}

std::map<int, planning::StateMessage> DdsExchange::states(planning::Stamp at, const Keep& keep) {
  std::map<int, planning::StateMessage> out;
  mail_.with_heard([&](const std::map<int, Heard>& heard) {
    for (const auto& [id, h] : heard) {
      const int sender = id;
      const auto* st = h.states.at_or_before(at, [&](const planning::StateMessage& m) {
        return keep(sender, mission::Channel::kState, planning::stamp_of(m));
      });
      if (st) out[sender] = *st;
    }
    return 0;
  });
  return out;
}

std::map<int, planning::RoundInputs> DdsExchange::rounds(const std::set<int>& from, planning::Stamp at,
                                                         const Keep& keep) {
  std::map<int, planning::RoundInputs> out;
  mail_.with_heard([&](const std::map<int, Heard>& heard) {
    for (int sender : from) {
      const auto it = heard.find(sender);
      if (it == heard.end()) continue;
      const Heard& h = it->second;
      const auto kept = [&](mission::Channel channel) {
        return [&, channel](const auto& m) { return keep(sender, channel, planning::stamp_of(m)); };
      };
      planning::RoundInputs in;
      if (const auto* p = h.plans.at_or_before(at, kept(mission::Channel::kRound))) in.plan = *p;
      if (const auto* p = h.prices.at_or_before(at, kept(mission::Channel::kRound))) in.prices = *p;
      age_sum_ += seconds_since(h.received);
      ++age_n_;
      if (in.plan || in.prices) out[sender] = std::move(in);
    }
    return 0;
  });
  return out;
}

std::set<dds::ParticipantKey> DdsExchange::writers_of(int sender) const { return inbox_->writers_of(sender); }

int DdsExchange::peers_matched() const {
  return static_cast<int>(s_.uavs.size()) - 1 - static_cast<int>(peers_unmatched().size());
}

std::vector<int> DdsExchange::peers_unmatched() const {
  // By participant, not by count: the agents of one process share their
  // readers (SharedInbox), so a writer's count of matched readers is not
  // its count of peers.
  const auto state_readers = state_w_->reader_participants(), round_readers = round_w_->reader_participants();
  std::vector<int> unmatched;
  for (const auto& uav : s_.uavs) {
    if (uav.id == self_) continue;
    const auto writers = writers_of(uav.id);
    if (std::none_of(writers.begin(), writers.end(),
                     [&](const auto& p) { return state_readers.count(p) && round_readers.count(p); }))
      unmatched.push_back(uav.id);
  }
  return unmatched;
}

bool DdsExchange::state_read_by(const std::set<dds::ParticipantKey>& participants) const {
  const auto readers = state_w_->reader_participants();
  return std::any_of(participants.begin(), participants.end(), [&](const auto& p) { return readers.count(p) > 0; });
}

int DdsExchange::samples_of_step(int sender, int step) {
  return mail_.with_heard([&](const std::map<int, Heard>& heard) {
    const auto it = heard.find(sender);
    if (it == heard.end()) return 0;
    const Heard& h = it->second;
    return h.states.count_step(step) + h.plans.count_step(step) + h.prices.count_step(step);
  });
}

unsigned long long DdsExchange::bytes_sent() const {
  return state_w_->bytes_written() + round_w_->bytes_written();
}

}  // namespace formation::agent
