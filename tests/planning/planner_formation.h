#pragma once
// A generated formation of LocalPlanners driven through round 0 and
// begin_step, as the swarm and the agents drive them: the delivery tests'
// fixture (who awaits whom, who sends to whom).

#include <map>
#include <memory>
#include <vector>

#include "formation/mission/radio.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"
#include "formation/model/scenario_generator.h"
#include "formation/planning/local_planner.h"

namespace formation::test {

struct PlannerFormation {
  model::Scenario s;
  std::vector<std::unique_ptr<planning::LocalPlanner>> planners;
  PlannerFormation(int n, double spacing, model::ShieldModel shield = model::ShieldModel::kFrozen) {
    model::GeneratorOptions g;
    g.uavs = n;
    g.spacing = spacing;
    s = model::parse_scenario(model::generate_scenario_yaml(g), "generated");
    s.shield = shield;
    planning::PlannerSettings settings;
    settings.solver = planning::solver_settings_for(s);
    for (const auto& uav : s.uavs) planners.push_back(std::make_unique<planning::LocalPlanner>(s, uav.id, settings));
  }
  // Round 0 of `step` and begin_step, with the radio losing round-0 states
  // as the swarm and the agents lose them (a lost state: the receiver keeps
  // the one of `step` − 1, here the round-0 state of the step before).
  void open(int step, const mission::Radio& radio, std::map<int, planning::StateMessage>& previous) {
    std::map<int, planning::StateMessage> now;
    for (auto& p : planners) now[p->id()] = p->open_step(step).state;
    for (auto& p : planners) {
      std::map<int, planning::StateMessage> heard;
      for (const auto& [id, st] : now) {
        if (id == p->id()) continue;
        if (!radio.drops(p->id(), id, mission::Channel::kState, step, 0)) heard[id] = st;
        else if (previous.count(id)) heard[id] = previous.at(id);
      }
      p->begin_step(heard, radio);
    }
    previous = now;
  }
  // Step 0 over a radio that loses nothing.
  void open_first_step() {
    const mission::Radio radio(s.safety.comm_range);
    std::map<int, planning::StateMessage> previous;
    open(0, radio, previous);
  }
  const planning::LocalPlanner& of(int id) const { return *planners[s.uav_index(id)]; }
};

}  // namespace formation::test
