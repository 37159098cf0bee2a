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
    swarm.start(step, options.rounds, false);
    while (swarm.advance()) {
    }
    swarm.log_step(step, log);
    if (options.verbose) spdlog::debug("step {}: {} UAVs, holds so far {}", step, swarm.alive(), swarm.telemetry().holds);
  }
  const Telemetry t = swarm.telemetry();
  log.holds = static_cast<long long>(t.holds);
  log.guarded = static_cast<long long>(t.guarded);
  log.stale = static_cast<long long>(t.stale);
  log.refused = static_cast<long long>(t.refused);
  log.one_sided = static_cast<long long>(t.one_sided);
  log.rounds_solved = static_cast<long long>(t.rounds_solved);
  log.link_fallbacks = static_cast<long long>(t.link_fallbacks);
  log.elastic_fallbacks = static_cast<long long>(t.elastic_fallbacks);
  log.split_shortfalls = static_cast<long long>(t.split_shortfalls);
  log.link_shortfalls = static_cast<long long>(t.link_shortfalls);
  log.max_split_shortfall_m = t.max_split_shortfall_m;
  log.max_link_shortfall_m = t.max_link_shortfall_m;
  log.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return log;
}

}  // namespace formation::sim
