#include "formation/log/progress.h"

#include <spdlog/spdlog.h>

namespace formation::log {

Progress::Progress(int steps, double dt, double period_s) : steps_(steps), dt_(dt), period_s_(period_s) {}

void Progress::update(int done, int alive, int uavs) {
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_).count() < period_s_) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  spdlog::info("progress: step {} of {} ({:.0f} %), t = {:g} s, {:.1f}x real time, {} of {} UAVs alive", done, steps_,
               steps_ > 0 ? 100.0 * done / steps_ : 100.0, done * dt_, wall > 0 ? done * dt_ / wall : 0.0, alive, uavs);
}

}  // namespace formation::log
