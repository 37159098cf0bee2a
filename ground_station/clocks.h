#pragma once
// Real time assumes the machines' clocks agree: every agent starts step k
// at the station's epoch + k dt by its own clock (docs/deployment.md,
// "Clocks"). From the smallest one-way delays of both directions.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "report_collector.h"

namespace formation::ground_station {

// Before the start only the agents' hellos have crossed, one way:
// (receipt − sending) is the agent's clock behind the station's plus the
// delay, so it is refused when beyond the limit either way (an agent ahead
// shows a negative value). None when every clock is within the limit.
std::optional<std::string> clock_refusal(const ReportCollector::ClockSamples& clocks, double max_skew_ms);

// Per UAV, from both ways: offset = (down − up) / 2 (its clock ahead of
// the station's), delay = (down + up) / 2 (one way, if symmetric).
nlohmann::json clock_figures(const ReportCollector::ClockSamples& clocks, double limit_ms);

}  // namespace formation::ground_station
