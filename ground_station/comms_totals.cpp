#include "comms_totals.h"

#include <algorithm>

#include "formation/dds/conversions.h"

namespace formation::ground_station {

void CommsTotals::add(const msg::UavState& m) {
  ++agents;
  sent += m.sent();
  received += m.received();
  rounds += m.round_received();
  states += m.state_received();
  dropped += m.dropped();
  planning.merge(dds::from_msg(m.planning()));
  bytes += m.bytes_sent();
  bytes_in += m.bytes_received();
  foreign += m.foreign();
  age += m.mean_age_s();
  wait += m.wait_s();
  publish += m.publish_s();
}

nlohmann::json CommsTotals::comms_json(int completed, unsigned long long refused, unsigned long long foreign_here,
                                       int deadline_misses) const {
  const double steps = std::max(1, completed);
  return {{"messages_sent", sent},
          {"messages_received", received},
          // Neighbour-only delivery (docs/distributed.md): a round
          // sample (plan and prices) reaches only the UAV it is addressed to.
          {"round_samples_received", rounds},
          {"round_samples_received_per_step", rounds / steps},
          // States reach only the UAVs that could be within
          // radio range (planning/state_scope.h); hellos not counted.
          {"state_samples_received", states},
          {"state_samples_received_per_step", states / steps},
          {"messages_dropped", dropped + refused},
          {"neighbour_misses", planning.misses()},
          {"holds", planning.holds},
          {"split_shortfalls", planning.split_shortfalls},
          {"max_split_shortfall_m", planning.max_split_shortfall_m},
          {"state_deadline_misses", deadline_misses},
          {"mean_age_s", agents == 0 ? 0.0 : age / agents},
          {"payload_bytes_sent", bytes},
          // Samples of another mission (another --mission on this domain), refused.
          {"foreign_samples_refused", foreign + foreign_here},
          {"payload_bytes_per_step", bytes / steps},
          // What the agents took, every delivery counted: a broadcast
          // sample counts once per reader here, once in the above.
          {"payload_bytes_received_per_step", bytes_in / steps}};
}

nlohmann::json CommsTotals::step_time_json(int completed) const {
  const double steps = std::max(1, completed);
  const double n = agents == 0 ? 1.0 : static_cast<double>(agents);
  return {{"solving", 1e3 * planning.plan_s / n / steps}, {"waiting", 1e3 * wait / n / steps},
          {"messaging", 1e3 * publish / n / steps}};
}

}  // namespace formation::ground_station
