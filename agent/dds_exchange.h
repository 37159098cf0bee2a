#pragma once
// The agent's transport (planning/exchange.h) over Fast DDS: its state and
// its rounds (plan and prices) on the UAVs' streams, written for this UAV,
// each sample taken only by the UAVs it names (the readers' recipients filter,
// applied on arrival: docs/distributed.md, "Who sends to whom"); what arrives
// (SharedInbox) is checked by its one contract (dds/conversions.h), decoded
// once and kept in the mailbox. A wait ends when every awaited UAV has sent or at the round's
// deadline; a UAV that made a wait expire, or is silent, is late and is not
// waited for again until it has caught up.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "formation.h"
#include "formation/dds/node.h"
#include "formation/model/scenario.h"
#include "formation/planning/exchange.h"
#include "mailbox.h"
#include "shared_inbox.h"

namespace formation::agent {

// Seconds of the steady clock since t0 (the agent's time accounting).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class DdsExchange final : public planning::Exchange {
 public:
  using Clock = std::chrono::steady_clock;
  // The end of the wait for (step, round).
  using Deadline = std::function<Clock::time_point(int step, int round)>;
  // Sets the report fields of a state sample (counters, timings) just
  // before it is written.
  using Decorate = std::function<void(msg::UavState&)>;

  // The writers and readers of UAV `self` on `node`, all made now so that
  // none is still being discovered mid-mission. `silence`: a UAV none of
  // whose samples arrived for this long is silent.
  // The process's readers (`inbox`, one agent's own or the agents' of
  // uav_agent --ids) deliver to `mail`.
  DdsExchange(dds::Node& node, Mailbox& mail, const model::Scenario& scenario, int self, Deadline deadline,
              Clock::duration silence, SharedInbox& inbox);

  void send_state(const planning::StateMessage& state, const model::Control& applied,
                  const std::optional<std::set<int>>& to) override;
  void send_round(const planning::PlanMessage& plan, const planning::PriceMessage& prices,
                  const std::vector<int>& to) override;
  void await(planning::Awaited what, planning::Stamp at, const std::set<int>& from) override;
  std::map<int, planning::StateMessage> states(planning::Stamp at, const Keep& keep) override;
  std::map<int, planning::RoundInputs> rounds(const std::set<int>& from, planning::Stamp at,
                                              const Keep& keep) override;

  void decorate_states(Decorate decorate) { decorate_ = std::move(decorate); }
  // This UAV's reports of steps first .. first + dds::kReplayWindow − 1
  // again, as first sent (a resumed ground station asks for what it
  // missed: the state stream is volatile, so a new reader hears none of its
  // history). Returns how many.
  int send_reports_again(int first);
  // Discovery: the peers all of whose endpoints with this UAV matched both
  // ways: one participant writes the peer's state and rounds to this UAV's
  // readers and reads this UAV's state and rounds. The others, by id.
  int peers_matched() const;
  std::vector<int> peers_unmatched() const;
  // Whether one of `participants` (the ground station's) reads this UAV's state.
  bool state_read_by(const std::set<dds::ParticipantKey>& participants) const;

  // Samples of `step` that arrived from `sender` (lost to the radio or not).
  int samples_of_step(int sender, int step);
  // UAVs that made a wait expire and have not caught up since.
  const std::set<int>& late() const { return late_; }
  // Samples refused on arrival (malformed, or for another UAV).
  unsigned long long refused() const { return mail_.refused_samples(); }
  unsigned long long sent() const { return sent_; }
  unsigned long long bytes_sent() const;
  double wait_s() const { return wait_s_; }
  double publish_s() const { return publish_s_; }
  // Mean age of the newest sample of the neighbours looked up for a round [s].
  double mean_age_s() const { return age_n_ ? age_sum_ / static_cast<double>(age_n_) : 0.0; }

 private:
  template <class W, class S>
  void write(W& writer, const S& sample);
  bool delivered(const std::map<int, Heard>& heard, int id, planning::Awaited what, planning::Stamp at) const;
  bool silent_in(const std::map<int, Heard>& heard, int id) const;
  // The participants writing both of `sender`'s topics to this UAV's readers.
  std::set<dds::ParticipantKey> writers_of(int sender) const;

  Mailbox& mail_;
  const model::Scenario& s_;
  int self_;
  Deadline deadline_;
  Clock::duration silence_;
  Decorate decorate_;
  std::unique_ptr<dds::Writer<msg::UavState>> state_w_;
  std::unique_ptr<dds::Writer<msg::RoundData>> round_w_;
  SharedInbox* inbox_;
  std::set<int> late_;
  std::map<int, msg::UavState> reports_;  // every report sent, by step
  Clock::time_point step_opened_ = Clock::now();
  unsigned long long sent_ = 0;
  double wait_s_ = 0, publish_s_ = 0, age_sum_ = 0;
  long age_n_ = 0;
};

}  // namespace formation::agent
