#pragma once
// What a receiver keeps of one sender's samples of one kind: the last few
// steps, by (step, round), so that it uses exactly the round it asks for
// even when a faster sender has already published the next one, and falls
// back to the newest older sample when one was late or lost. The DDS agent's
// mailbox and the in-process swarm keep the same history, so a lost sample
// is replaced by the same older one on both transports.

#include <algorithm>
#include <iterator>
#include <map>

#include "formation/planning/messages.h"

namespace formation::planning {

// When a sample was made: step, then round; round −1 (the report after the
// step) comes after every exchange round of that step.
struct Stamp {
  int step = 0, round = 0;
  static Stamp of(int step, int round) { return {step, round}; }
  long long order() const { return static_cast<long long>(step) * (1 << 20) + (round < 0 ? (1 << 20) - 1 : round); }
};

inline Stamp stamp_of(const StateMessage& m) { return {m.step, m.round}; }
inline Stamp stamp_of(const PlanMessage& m) { return {m.step, m.round}; }
inline Stamp stamp_of(const PriceMessage& m) { return {m.step, m.round}; }

// M needs a stamp_of(const M&) found by argument-dependent lookup.
template <class M>
class History {
 public:
  // Keeps samples of the last `steps` steps only (3 by default: plans and
  // prices older than that are not used; states are kept for a horizon,
  // state_steps()).
  static constexpr int kSteps = 3;
  explicit History(int steps = kSteps) : steps_(steps) {}
  void put(const M& m) {
    const Stamp s = stamp_of(m);
    samples_[s.order()] = m;
    while (!samples_.empty() && stamp_of(samples_.begin()->second).step < s.step - steps_)
      samples_.erase(samples_.begin());
  }
  // The newest sample made at or before `s` that `keep(sample)` accepts
  // (the radio has not lost it, it was addressed to the receiver); none
  // when there is no such sample.
  template <class Keep>
  const M* at_or_before(Stamp s, Keep keep) const {
    for (auto it = samples_.upper_bound(s.order()); it != samples_.begin();) {
      --it;
      if (keep(it->second)) return &it->second;
    }
    return nullptr;
  }
  const M* at_or_before(Stamp s) const {
    return at_or_before(s, [](const M&) { return true; });
  }
  int count_step(int step) const {
    int n = 0;
    for (const auto& [order, m] : samples_) n += stamp_of(m).step == step;
    return n;
  }
  // A sample made at or after `s` has arrived (lost or not: a receiver
  // knows a sample came even when its radio drops it).
  bool reached(Stamp s) const { return !samples_.empty() && samples_.rbegin()->first >= s.order(); }

 private:
  int steps_;
  std::map<long long, M> samples_;
};

// How many steps of a UAV's states a receiver keeps: a state up to a
// horizon old still couples a pair (LocalPlanner::begin_step), so under
// heavy loss a neighbour whose last few states were all lost is guarded
// from the newest one kept, never forgotten while it could be in reach.
inline int state_steps(int horizon) { return std::max(History<StateMessage>::kSteps, horizon + 1); }

}  // namespace formation::planning
