#include "clocks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace formation::ground_station {

std::optional<std::string> clock_refusal(const ReportCollector::ClockSamples& clocks, double max_skew_ms) {
  for (const auto& [id, up] : clocks.up_s) {
    const double behind_ms = 1e3 * up;
    if (std::abs(behind_ms) > max_skew_ms)
      return fmt::format(
          "UAV {}'s clock is {:.0f} ms {} the station's (from its hellos, delay included): above the limit of {:.0f} ms "
          "(--max-clock-skew-ms); synchronise the machines' clocks (NTP, chrony) before a real-time mission",
          id, std::abs(behind_ms), behind_ms > 0 ? "behind" : "ahead of", max_skew_ms);
  }
  return std::nullopt;
}

nlohmann::json clock_figures(const ReportCollector::ClockSamples& clocks, double limit_ms) {
  nlohmann::json per_uav = nlohmann::json::object();
  double worst = 0;
  for (const auto& [id, up] : clocks.up_s) {
    const auto down = clocks.down_s.find(id);
    if (down == clocks.down_s.end()) continue;
    const double offset = 0.5 * (down->second - up), delay = 0.5 * (down->second + up);
    per_uav[std::to_string(id)] = {{"offset_ms", 1e3 * offset}, {"delay_ms", 1e3 * delay}};
    worst = std::max(worst, std::abs(1e3 * offset));
  }
  return {{"limit_ms", limit_ms}, {"max_abs_offset_ms", worst}, {"per_uav", per_uav}};
}

}  // namespace formation::ground_station
