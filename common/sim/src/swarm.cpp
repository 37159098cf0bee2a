#include "formation/sim/swarm.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "swarm_engine.h"

namespace formation::sim {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

SwarmLog run_swarm_mission(const model::Scenario& s, const SwarmOptions& options) {
  const auto start = Clock::now();
  SwarmLog log;
  Swarm swarm(s, options);
  const int steps = options.max_steps >= 0 ? std::min(options.max_steps, s.time.steps()) : s.time.steps();
  for (int step = 0; step < steps; ++step) {
    swarm.apply_faults(step, &log);
    if (swarm.alive() == 0) break;
    if (options.progress) options.progress(step, swarm.alive());
    swarm.refresh_threats(step);
    swarm.start(step, options.round_limits(), false);
    while (swarm.advance()) {
    }
    swarm.log_step(step, log);
    if (options.verbose) spdlog::debug("step {}: {} UAVs, holds so far {}", step, swarm.alive(), swarm.telemetry().holds);
  }
  log.planning = swarm.telemetry();
  log.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return log;
}

}  // namespace formation::sim
