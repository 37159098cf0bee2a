#include "formation/model/step_figures.h"

#include <algorithm>
#include <cmath>

#include "formation/model/communication_graph.h"
#include "formation/model/threat_geometry.h"

namespace formation::model {

std::vector<StepFigures> step_figures(const ScenarioTimeline& timeline, const std::vector<TrajectoryRow>& rows) {
  std::vector<StepFigures> out;
  for (const auto& step : group_by_step(rows)) {
    StepFigures f;
    f.t = step.front().t;
    const Scenario s = as_flown(timeline.at(f.t), step);
    std::vector<JammerPosition> jammers;
    std::vector<Eigen::Vector3d> p;
    std::vector<bool> alive;
    for (const auto& r : step) {
      const int u = s.uav_index(r.id);
      if (u >= 0 && s.uavs[u].role != Role::kReconnaissance) jammers.push_back({u, r.p, r.alive});
      p.push_back(r.p);
      alive.push_back(r.alive);
    }
    for (size_t a = 0; a < step.size(); ++a) {
      const TrajectoryRow& r = step[a];
      UavStepFigures u;
      u.id = r.id;
      u.alive = r.alive;
      u.altitude = r.p.z();
      u.terrain = terrain_height(s, r.p.x(), r.p.y(), f.t);
      if (r.alive && s.uav_index(r.id) >= 0)
        for (size_t k = 0; k < s.threats.size(); ++k) {
          u.detected = u.detected || radar_detects(s, static_cast<int>(k), r.p, f.t, jammers);
          u.exposed = u.exposed || missile_exposed(s, static_cast<int>(k), r.p, f.t, jammers);
        }
      f.uavs.push_back(u);
      if (!r.alive) continue;
      for (size_t b = a + 1; b < step.size(); ++b)
        if (step[b].alive) f.min_separation = std::min(f.min_separation, (r.p - step[b].p).norm());
    }
    for (const auto& l : backbone_links(p, links_in_range(p, alive, s.safety.comm_range)))
      f.longest_backbone = std::max(f.longest_backbone, l.distance);
    // The sectors of radar_effective_range and missile_protected.
    for (const auto& j : jammers) {
      if (!j.alive) continue;
      const UavSpec& uav = s.uavs[j.uav_index];
      for (const auto& threat : s.threats) {
        if (!threat.active_at(f.t) || !works_against(uav, threat.id)) continue;
        const Eigen::Vector3d to_jammer = j.position - threat.position;
        JammedSector sector;
        sector.jammer = uav.id;
        sector.threat = threat.id;
        sector.site = threat.position.head<2>();
        sector.bearing = std::atan2(to_jammer.y(), to_jammer.x());
        sector.outer = threat.range;
        if (uav.role == Role::kRadarJammer && threat.kind == ThreatKind::kRadar) {
          if (to_jammer.norm() > uav.jamming_range) continue;
          sector.half_angle = 0.5 * uav.aperture_deg * kDegToRad;
          sector.inner = threat.jammed_range;
        } else if (uav.role == Role::kMissileJammer && threat.kind == ThreatKind::kMissile) {
          sector.half_angle = threat.aperture_deg * kDegToRad;
          sector.inner = std::min(to_jammer.norm(), threat.range);
        } else {
          continue;
        }
        f.sectors.push_back(sector);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace formation::model
