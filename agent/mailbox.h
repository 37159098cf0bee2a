#pragma once
// What an agent has heard from the others, filled from the DDS threads and
// read by the agent loop. Every state, plan and price sample arrives here
// decoded and checked (dds_exchange.cpp: a refused sample never gets this
// far) and is kept under its (step, round) for the last few steps, so the
// agent uses exactly the round it asks for even when a faster neighbour has
// already published the next one: that is what makes two lockstep runs
// identical.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation.h"
#include "formation/dds/conversions.h"
#include "formation/planning/history.h"
#include "formation/planning/messages.h"

namespace formation::agent {

using planning::History;
using planning::Stamp;

struct Heard {
  explicit Heard(int state_steps) : states(state_steps) {}
  History<planning::StateMessage> states;
  History<planning::PlanMessage> plans;
  History<planning::PriceMessage> prices;
  std::chrono::steady_clock::time_point received;
};

// Commands for the agent loop, applied at the start of the step they name.
struct PendingCommand {
  dds::CommandKind kind = dds::CommandKind::kStep;
  int step = 0;
  std::vector<int> uavs;
  double value = 0;          // loss
  int assignment_epoch = 0;  // assign
  std::vector<int> members;  // assign
};

class Mailbox {
 public:
  // `state_steps`: how many steps of each sender's states are kept
  // (planning::state_steps of the horizon).
  explicit Mailbox(int state_steps = History<planning::StateMessage>::kSteps) : state_steps_(state_steps) {}
  // `received` is the time of the newest sample of any kind from that UAV:
  // how its silence is judged, from its own samples only.
  void put_state(const planning::StateMessage& s) {
    std::lock_guard lock(mutex_);
    Heard& h = heard_.try_emplace(s.id, state_steps_).first->second;
    h.states.put(s);
    h.received = std::chrono::steady_clock::now();
    ++received_;
    if (s.step >= 0) ++state_received_;
    wake();
  }
  // A round sample: its plan and its prices (the radio loses the two
  // together, as the wire does: mission/radio.h).
  void put_round(const planning::PlanMessage& plan, const planning::PriceMessage& prices) {
    std::lock_guard lock(mutex_);
    Heard& h = heard_.try_emplace(plan.id, state_steps_).first->second;
    h.plans.put(plan);
    h.prices.put(prices);
    h.received = std::chrono::steady_clock::now();
    ++received_;
    ++round_received_;
    wake();
  }
  // A state or round sample refused on arrival (counted, never stored).
  void refuse() { ++refused_samples_; }
  unsigned long long refused_samples() const { return refused_samples_.load(); }
  // The ground station's track of one UAV (formation/tracks).
  void put_track(const msg::UavState& s) {
    std::lock_guard lock(mutex_);
    if (!track_ || s.step() > track_->step()) track_ = s;
    wake();
  }
  std::optional<msg::UavState> wait_for_track(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    wait(lock, deadline, [&] { return track_.has_value(); });
    return track_;
  }
  // The ground station republishes the whole map at every revision, one
  // sample per slot (its order); a revision counts once all of its slots
  // are here. `threat`: the sample decoded and checked (dds::from_msg),
  // kept as it is.
  void put_threat(const msg::Threat& t, model::Threat threat) {
    std::lock_guard lock(mutex_);
    threats_[t.order()] = {t.revision(), t.order(), t.map_size(), std::move(threat)};
    int of_revision = 0;
    for (const auto& [slot, m] : threats_) of_revision += m.revision == t.revision();
    if (t.revision() > threat_revision_ && of_revision >= t.map_size()) {
      threat_revision_ = t.revision();
      ++threat_updates_;
    }
    wake();
  }
  void put_command(const msg::Command& c) {
    std::lock_guard lock(mutex_);
    // The commands topic is checked like every other: a malformed command
    // is refused and counted, never half-applied.
    if (!dds::check_command(c).empty()) {
      ++refused_commands_;
      return;
    }
    const dds::CommandKind kind = *dds::command_kind_from_wire(c.kind().to_string());
    // Every command carries the ground station's assignment in force; its
    // members ride on "assign" and on the real-time "start" it repeats.
    if ((kind == dds::CommandKind::kAssign || kind == dds::CommandKind::kStart) &&
        c.assignment_epoch() > assignment_.epoch) {
      assignment_.epoch = c.assignment_epoch();
      assignment_.step = c.step();
      assignment_.members.assign(c.members().begin(), c.members().end());
    }
    ground_station_heard_ = std::chrono::steady_clock::now();
    if (kind == dds::CommandKind::kStep) {
      latest_step_ = std::max(latest_step_, c.step());
      required_revision_[c.step()] = c.threat_revision();
    } else if (kind == dds::CommandKind::kStop) {
      stop_ = true;
    } else if (kind == dds::CommandKind::kStart) {
      if (!epoch_ns_) epoch_ns_ = c.epoch_ns();
    } else if (kind == dds::CommandKind::kAssign) {
      // Held in assignment_ above.
    } else if (kind == dds::CommandKind::kReplay) {
      replays_.push_back(c.step());
    } else {
      commands_.push_back({kind, c.step(), std::vector<int>(c.uavs().begin(), c.uavs().end()), c.value(),
                           c.assignment_epoch(), std::vector<int>(c.members().begin(), c.members().end())});
    }
    wake();
  }

  // Waits until `ready(heard)` holds, a stop arrives, or the deadline passes.
  template <class Pred>
  bool wait_until(std::chrono::steady_clock::time_point deadline, Pred ready) {
    std::unique_lock lock(mutex_);
    wait(lock, deadline, [&] { return ready(heard_); });
    return ready(heard_);
  }
  // Lockstep: until the ground station has opened `step` and the threat map
  // it requires for that step has arrived.
  bool wait_for_step(int step, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    const auto open = [&] {
      if (latest_step_ < step) return false;
      const auto it = required_revision_.find(step);
      return it == required_revision_.end() || threat_revision_ >= it->second;
    };
    wait(lock, deadline, open);
    if (!open() || stop_) return false;
    required_revision_.erase(required_revision_.begin(), required_revision_.lower_bound(step));
    return true;
  }
  // Whether `step` is opened and waits only for its threat map.
  bool waiting_for_threats(int step) {
    std::lock_guard lock(mutex_);
    const auto it = required_revision_.find(step);
    return latest_step_ >= step && it != required_revision_.end() && threat_revision_ < it->second;
  }
  // What wait_for_step(step) still waits for, in words: said by the agent
  // when a step has not opened for seconds, so a stall names its cause.
  std::string step_wait(int step) {
    std::lock_guard lock(mutex_);
    if (latest_step_ < step)
      return "the ground station's command opening step " + std::to_string(step) + " (newest opened: " +
             std::to_string(latest_step_) + ")";
    const auto it = required_revision_.find(step);
    if (it == required_revision_.end() || threat_revision_ >= it->second) return "nothing (the step is open)";
    int held = 0, size = 0;
    for (const auto& [slot, m] : threats_)
      if (m.revision == it->second) {
        ++held;
        size = m.map_size;
      }
    std::string text = "threat map revision " + std::to_string(it->second) + ", of which " + std::to_string(held) +
                       " threats arrived";
    if (size > 0) text += " of " + std::to_string(size);
    text += " (complete revision held: " + std::to_string(threat_revision_) + ")";
    return text;
  }
  std::optional<long long> wait_for_epoch(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    wait(lock, deadline, [&] { return epoch_ns_.has_value(); });
    return stop_ ? std::nullopt : epoch_ns_;
  }
  bool stopped() {
    std::lock_guard lock(mutex_);
    return stop_;
  }
  // The first steps of the reports a resumed ground station asked for
  // again since the last call ("replay").
  std::vector<int> take_replays() {
    std::lock_guard lock(mutex_);
    return std::exchange(replays_, {});
  }
  // Takes the commands that apply at or before `step`, in the order sent.
  std::vector<PendingCommand> take_commands(int step) {
    std::lock_guard lock(mutex_);
    std::vector<PendingCommand> due;
    for (auto it = commands_.begin(); it != commands_.end();) {
      if (it->step <= step) {
        due.push_back(*it);
        it = commands_.erase(it);
      } else {
        ++it;
      }
    }
    return due;
  }
  // The newest complete threat map, in the ground station's order, if it
  // changed since the last call.
  std::optional<std::vector<model::Threat>> threats_if_changed() {
    std::lock_guard lock(mutex_);
    if (threat_updates_ == threat_updates_seen_) return std::nullopt;
    threat_updates_seen_ = threat_updates_;
    std::vector<const HeldThreat*> of_revision;
    for (const auto& [slot, m] : threats_)
      if (m.revision == threat_revision_) of_revision.push_back(&m);
    std::stable_sort(of_revision.begin(), of_revision.end(),
                     [](const HeldThreat* a, const HeldThreat* b) { return a->order < b->order; });
    std::vector<model::Threat> map;
    for (const HeldThreat* m : of_revision) map.push_back(m->threat);
    return map;
  }
  template <class F>
  auto with_heard(F f) {
    std::lock_guard lock(mutex_);
    return f(heard_);
  }
  // The newest assignment the ground station announced (epoch 0: the file's).
  struct AnnouncedAssignment {
    int epoch = 0;
    int step = 0;
    std::vector<int> members;
  };
  AnnouncedAssignment assignment() {
    std::lock_guard lock(mutex_);
    return assignment_;
  }
  int latest_step() {
    std::lock_guard lock(mutex_);
    return latest_step_;
  }
  std::chrono::steady_clock::time_point ground_station_heard() {
    std::lock_guard lock(mutex_);
    return ground_station_heard_;
  }
  unsigned long long received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  unsigned long long round_received() {
    std::lock_guard lock(mutex_);
    return round_received_;
  }
  unsigned long long state_received() {
    std::lock_guard lock(mutex_);
    return state_received_;
  }
  unsigned long long refused_commands() {
    std::lock_guard lock(mutex_);
    return refused_commands_;
  }

 private:
  // The agent loop is the one thread that waits. The DDS threads wake it only
  // once what it waits for holds, judged under the lock: at 24 UAVs each agent
  // takes about 55 round samples a step, and waking the loop for each to find
  // it still incomplete cost a context switch per sample on two cores.
  template <class Ready>
  void wait(std::unique_lock<std::mutex>& lock, std::chrono::steady_clock::time_point deadline, Ready ready) {
    waiting_for_ = [&] { return stop_ || ready(); };
    changed_.wait_until(lock, deadline, waiting_for_);
    waiting_for_ = nullptr;
  }
  void wake() {
    if (!waiting_for_ || waiting_for_()) changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<bool()> waiting_for_;  // set while the agent loop waits
  int state_steps_;
  std::map<int, Heard> heard_;
  struct HeldThreat {
    int revision = 0;
    int order = 0;
    int map_size = 0;
    model::Threat threat;
  };
  std::map<int, HeldThreat> threats_;  // by slot (the sample's order)
  int threat_revision_ = -1;
  unsigned long long refused_commands_ = 0;
  std::atomic<unsigned long long> refused_samples_{0};
  unsigned long long threat_updates_ = 0, threat_updates_seen_ = 0;
  std::map<int, int> required_revision_;
  std::deque<PendingCommand> commands_;
  std::vector<int> replays_;
  std::optional<long long> epoch_ns_;
  std::optional<msg::UavState> track_;
  AnnouncedAssignment assignment_;
  std::chrono::steady_clock::time_point ground_station_heard_ = std::chrono::steady_clock::now();
  int latest_step_ = -1;
  bool stop_ = false;
  unsigned long long received_ = 0, round_received_ = 0, state_received_ = 0;
};

}  // namespace formation::agent
