#pragma once
// A small three-UAV scenario whose horizon reaches every kind of threat (a
// radar, a missile site, a mountain): the model tests' fixture for terms
// that must all be active at once.

#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace formation::fixtures {

inline model::Scenario near_threats() {
  return model::parse_scenario(R"(
name: near-threats
time: {dt: 1.0, duration: 10, horizon: 6}
limits: {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2}
safety: {d_min: 40, comm_range: 3000, link_margin: 500}
leader: {position: [0, 0, 800], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 800], speed: 40, weight: 0.4}
  - {id: 2, role: radar_jammer, position: [-100, 60, 700], speed: 40, target: r1, weight: 0.3}
  - {id: 3, role: missile_jammer, position: [-200, -80, 900], speed: 40, target: m1, weight: 0.3}
threats:
  - {id: r1, type: radar, position: [300, 600, 0], range: 1200, jammed_range: 400}
  - {id: m1, type: missile, position: [900, 0, 0], range: 2000, aperture_deg: 10}
  - {id: hill, type: mountain, center: [250, 0], radius: 150, sides: 5, height: 700}
)",
                        "near-threats.yaml");
}

}  // namespace formation::fixtures
