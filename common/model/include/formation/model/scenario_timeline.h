#pragma once
// The scenario as it was while flying: the file's version from t = 0, then
// one version per change made at run time (a threat injected, moved or
// removed by the operator). Metrics of a step are computed against the
// version in force at that step, so they describe what was actually flown.

#include <deque>
#include <utility>

#include "formation/model/scenario.h"

namespace formation::model {

class ScenarioTimeline {
 public:
  explicit ScenarioTimeline(Scenario initial);

  // A new version in force from time `t` on; `t` must not precede the
  // latest change (std::invalid_argument otherwise).
  void change_at(double t, Scenario version);

  // References stay valid while versions are added (a deque never moves
  // its elements on push_back).
  const Scenario& at(double t) const;  // the version in force at t
  const Scenario& initial() const { return versions_.front().second; }
  const Scenario& current() const { return versions_.back().second; }
  int changes() const { return static_cast<int>(versions_.size()) - 1; }
  // (time from which it is in force, version); the first one's time is −∞.
  const std::deque<std::pair<double, Scenario>>& versions() const { return versions_; }

 private:
  std::deque<std::pair<double, Scenario>> versions_;
};

}  // namespace formation::model
