#pragma once
// The agents' figures as the ground station sums them into results.json
// (`planning`, `comms`, `step_time_ms`): each agent's last report carries
// its cumulative counters (agent/uav_agent.cpp, fill_report): its planner's
// planning::Telemetry, summed here with Telemetry::merge and written with
// planning::to_json (a new planning figure is added in telemetry.h), and its
// transport's, summed in add() and written in comms_json() or
// step_time_json().

#include <nlohmann/json.hpp>

#include "formation.h"
#include "formation/planning/telemetry.h"

namespace formation::ground_station {

struct CommsTotals {
  planning::Telemetry planning;  // every agent's planner
  unsigned long long sent = 0, received = 0, rounds = 0, states = 0, bytes_in = 0, dropped = 0, bytes = 0, foreign = 0;
  double age = 0, wait = 0, publish = 0;
  int agents = 0;

  // One agent's last report.
  void add(const msg::UavState& last_report);
  // `steps` flown; `refused`, `foreign_here` and `deadline_misses` are the
  // station's own: samples it refused, other missions' samples it dropped,
  // state deadlines its readers missed.
  nlohmann::json comms_json(int steps, unsigned long long refused, unsigned long long foreign_here,
                            int deadline_misses) const;
  // Mean per agent and step [ms]: local solving, waiting for neighbours
  // and the clock, writing samples.
  nlohmann::json step_time_json(int steps) const;
};

}  // namespace formation::ground_station
