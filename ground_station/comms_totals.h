#pragma once
// The agents' figures as the ground station sums them into results.json
// (`comms`, `step_time_ms`): each agent's last report carries its
// cumulative counters (agent/uav_agent.cpp, fill_report: the planner's
// planning::Telemetry and its transport's). A new figure is carried by the
// report sample (idl/formation.idl), summed in add() and written in
// comms_json() or step_time_json(), here together.

#include <nlohmann/json.hpp>

#include "formation.h"

namespace formation::ground_station {

struct CommsTotals {
  unsigned long long sent = 0, received = 0, rounds = 0, states = 0, bytes_in = 0, dropped = 0, misses = 0, holds = 0,
                     shortfalls = 0, bytes = 0, foreign = 0;
  double max_shortfall = 0;
  double age = 0, solve = 0, wait = 0, publish = 0;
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
