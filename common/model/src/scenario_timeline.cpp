#include "formation/model/scenario_timeline.h"

#include <stdexcept>
#include <string>

namespace formation::model {

ScenarioTimeline::ScenarioTimeline(Scenario initial) {
  versions_.emplace_back(-1e300, std::move(initial));
}

void ScenarioTimeline::change_at(double t, Scenario version) {
  if (t < versions_.back().first)
    throw std::invalid_argument("scenario change at t = " + std::to_string(t) +
                                " precedes the latest change at t = " + std::to_string(versions_.back().first));
  // Several changes at one time collapse into the last.
  if (versions_.size() > 1 && t == versions_.back().first) versions_.back().second = std::move(version);
  else versions_.emplace_back(t, std::move(version));
}

const Scenario& ScenarioTimeline::at(double t) const {
  // Changes are few (operator commands); a linear scan from the back is enough.
  for (auto it = versions_.rbegin(); it != versions_.rend(); ++it)
    if (t >= it->first - 1e-9) return it->second;
  return versions_.front().second;
}

}  // namespace formation::model
