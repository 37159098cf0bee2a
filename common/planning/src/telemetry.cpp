#include "formation/planning/telemetry.h"

#include <algorithm>

namespace formation::planning {

void Telemetry::add(const RoundReport& round, double seconds) {
  stale += round.stale;
  holds += round.held;
  guarded += round.guarded;
  one_sided += round.one_sided;
  refused += round.refused;
  rounds_solved += round.solved;
  link_fallbacks += round.solved && round.usable && round.fallback == 2;
  elastic_fallbacks += round.solved && round.usable && round.fallback == 3;
  if (round.split_shortfall_m > kShortfallTolerance_m) {
    ++split_shortfalls;
    max_split_shortfall_m = std::max(max_split_shortfall_m, round.split_shortfall_m);
  }
  if (round.link_shortfall_m > kShortfallTolerance_m) {
    ++link_shortfalls;
    max_link_shortfall_m = std::max(max_link_shortfall_m, round.link_shortfall_m);
  }
  plan_s += seconds;
  last_solve_ms = round.solve_ms;
  last_status = round.solved ? static_cast<int>(round.outcome) : 0;
}

void Telemetry::merge(const Telemetry& other) {
  for_each_figure([&](const char*, auto field, Combine how) {
    this->*field = how == Combine::kSum ? this->*field + other.*field : std::max(this->*field, other.*field);
  });
}

nlohmann::json to_json(const Telemetry& t) {
  nlohmann::json out = nlohmann::json::object();
  for_each_figure([&](const char* name, auto field, Combine) { out[name] = t.*field; });
  return out;
}

}  // namespace formation::planning
