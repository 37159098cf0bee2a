#pragma once
// What the agents tell the ground station, filled from the DDS threads and
// read by the station's loop, its lock inside: the hellos before the start,
// each UAV's newest sample, the reports (round −1 states) by step, and the
// clock samples of both ways (docs/deployment.md, "Clocks").

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

#include "formation.h"

namespace formation::ground_station {

class ReportCollector {
 public:
  using Clock = std::chrono::steady_clock;

  // `interrupted` ends every wait (SIGINT/SIGTERM).
  explicit ReportCollector(const std::atomic<bool>& interrupted) : interrupted_(interrupted) {}

  // A checked state sample of its UAV: a hello (step −1), a round-0 state or a report.
  void put(const msg::UavState& m);

  // The UAVs that said hello, and when the newest of them was first heard.
  int hellos() const;
  Clock::time_point last_hello() const;
  // When a sample of `id` last came (none yet: nullopt).
  std::optional<Clock::time_point> heard(int id) const;

  // Per UAV: up = min(station's clock at receipt − its clock at sending),
  // down = its own min(its clock at receipt − the station's at sending).
  struct ClockSamples {
    std::map<int, double> up_s, down_s;
  };
  ClockSamples clock_samples() const;

  // What the wait for a step's reports sees, under the lock.
  class View {
   public:
    int hellos() const;
    bool reported(int step, int id) const;
    int reports(int step) const;
    std::optional<Clock::time_point> heard(int id) const;

   private:
    friend class ReportCollector;
    explicit View(const ReportCollector& c) : c_(c) {}
    const ReportCollector& c_;
  };
  // Waits until `ready(view)` holds, the deadline passes or the process is
  // interrupted; whether it holds (false when interrupted).
  template <class Ready>
  bool wait_until(Clock::time_point deadline, Ready ready) {
    std::unique_lock lock(mutex_);
    const View view(*this);
    return changed_.wait_until(lock, deadline, [&] { return ready(view) || interrupted_; }) && !interrupted_;
  }

  // The reports of `step`, and those of earlier steps that came after
  // their step was collected (by step, then UAV); all of them are
  // forgotten, with everything older.
  struct Collected {
    std::map<int, msg::UavState> now;                      // by UAV id
    std::map<int, std::map<int, msg::UavState>> late;      // by step, then UAV id
  };
  Collected take(int step);

 private:
  const std::atomic<bool>& interrupted_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::set<int> hello_;
  std::map<int, Clock::time_point> heard_;        // newest sample of each UAV
  std::map<int, Clock::time_point> heard_first_;  // first sample of each UAV
  std::map<int, std::map<int, msg::UavState>> reports_;  // by step, then UAV id
  ClockSamples clocks_;
};

// This machine's system clock [ns since the epoch].
long long unix_now_ns();

}  // namespace formation::ground_station
