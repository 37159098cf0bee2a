#pragma once
// The progress line of a long run, logged at most once per period:
//   progress: step 120 of 200 (60 %), t = 119 s, 4.1x real time, 24 of 24 UAVs alive

#include <chrono>

namespace formation::log {

class Progress {
 public:
  explicit Progress(int steps, double dt, double period_s = 5.0);
  // `done` steps flown so far, `alive` of `uavs` UAVs flying.
  void update(int done, int alive, int uavs);

 private:
  using Clock = std::chrono::steady_clock;
  int steps_;
  double dt_, period_s_;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

}  // namespace formation::log
