#pragma once
// The mission step by step, for pictures (report.html) rather than for one
// number: at each step the closest pair, the longest backbone link, every
// UAV's altitude against the terrain under it and whether a radar sees it or
// a missile site can engage it, and the sectors the jammers cover. Computed
// with the same geometry as the metrics (threat_geometry.h), against the
// threat map in force at that step and the formation as flown (as_flown).

#include <limits>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/scenario_timeline.h"

namespace formation::model {

struct UavStepFigures {
  int id = 0;
  bool alive = true;
  double altitude = 0;   // z [m]
  double terrain = 0;    // exact terrain height under it [m]
  bool detected = false; // inside a radar's effective range
  bool exposed = false;  // inside a missile site's range, not shielded
};

// A sector drawn on the map: from `site`, around the direction `bearing`
// [rad, from +x], half-angle `half_angle` [rad], between radii `inner` and
// `outer` [m]. Radar: where the radar sees only to its burn-through range
// (the jammer within its reach). Missile: where the site is shielded.
struct JammedSector {
  int jammer = 0;  // UAV id
  std::string threat;
  Eigen::Vector2d site{0, 0};
  double bearing = 0, half_angle = 0, inner = 0, outer = 0;
};

struct StepFigures {
  double t = 0;
  // +inf with fewer than two live UAVs.
  double min_separation = std::numeric_limits<double>::infinity();
  double longest_backbone = 0;  // the longest link of the backbone (0 without links)
  std::vector<UavStepFigures> uavs;  // the step's rows, in id order
  std::vector<JammedSector> sectors;
};

std::vector<StepFigures> step_figures(const ScenarioTimeline& timeline, const std::vector<TrajectoryRow>& rows);

}  // namespace formation::model
