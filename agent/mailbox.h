#pragma once
// What an agent has heard from the others: the newest state, plan and
// prices of every UAV, filled from the DDS threads, read by the agent loop.

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>

#include "formation.h"

namespace formation::agent {

struct Heard {
  msg::UavState state;
  msg::PredictedPlan plan;
  msg::DualPrices prices;
  bool has_state = false, has_plan = false, has_prices = false;
  std::chrono::steady_clock::time_point received;
};

class Mailbox {
 public:
  void put_state(const msg::UavState& s) {
    std::lock_guard lock(mutex_);
    Heard& h = heard_[s.id()];
    if (h.has_state && newer(h.state.step(), h.state.round(), s.step(), s.round())) return;
    h.state = s;
    h.has_state = true;
    h.received = std::chrono::steady_clock::now();
    ++received_;
    changed_.notify_all();
  }
  void put_plan(const msg::PredictedPlan& p) {
    std::lock_guard lock(mutex_);
    Heard& h = heard_[p.id()];
    if (h.has_plan && newer(h.plan.step(), h.plan.round(), p.step(), p.round())) return;
    h.plan = p;
    h.has_plan = true;
    ++received_;
    changed_.notify_all();
  }
  void put_prices(const msg::DualPrices& p) {
    std::lock_guard lock(mutex_);
    Heard& h = heard_[p.id()];
    if (h.has_prices && newer(h.prices.step(), h.prices.round(), p.step(), p.round())) return;
    h.prices = p;
    h.has_prices = true;
    ++received_;
    changed_.notify_all();
  }
  void put_command(const msg::Command& c) {
    std::lock_guard lock(mutex_);
    if (c.kind() == "step") latest_step_ = std::max(latest_step_, c.step());
    if (c.kind() == "stop") stop_ = true;
    changed_.notify_all();
  }

  // Waits until `ready(heard)` holds or the deadline passes; returns ready's value.
  template <class Pred>
  bool wait_until(std::chrono::steady_clock::time_point deadline, Pred ready) {
    std::unique_lock lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return ready(heard_) || stop_; }) && !stop_
               ? true
               : ready(heard_);
  }
  bool wait_for_step(int step, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [&] { return latest_step_ >= step || stop_; });
    return latest_step_ >= step && !stop_;
  }
  bool stopped() {
    std::lock_guard lock(mutex_);
    return stop_;
  }
  std::map<int, Heard> snapshot() {
    std::lock_guard lock(mutex_);
    return heard_;
  }
  unsigned long long received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

 private:
  // True when (s0, r0) is later than (s1, r1); round −1 (report) ends a step.
  static bool newer(int s0, int r0, int s1, int r1) {
    const int a = r0 < 0 ? 1 << 20 : r0, b = r1 < 0 ? 1 << 20 : r1;
    return s0 > s1 || (s0 == s1 && a > b);
  }
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<int, Heard> heard_;
  int latest_step_ = -1;
  bool stop_ = false;
  unsigned long long received_ = 0;
};

}  // namespace formation::agent
