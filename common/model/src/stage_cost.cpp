#include "formation/model/stage_cost.h"

#include <algorithm>
#include <cmath>

#include "formation_terms.h"

namespace formation::model {

StageCost& StageCost::operator+=(const StageCost& o) {
  tracking += o.tracking;
  speed += o.speed;
  turn += o.turn;
  climb += o.climb;
  energy += o.energy;
  slack += o.slack;
  missile_exposure += o.missile_exposure;
  return *this;
}

std::vector<JammerPosition> jammers_of(const Scenario& s, const std::vector<TrajectoryRow>& step) {
  std::vector<JammerPosition> out;
  for (const auto& r : step) {
    const int u = s.uav_index(r.id);
    if (u >= 0 && s.uavs[u].role != Role::kReconnaissance) out.push_back({u, r.p, r.alive});
  }
  return out;
}

namespace {

// The largest violation of the rows the planner makes elastic: terrain
// (its footprint indicator above the height it may fly at) and radar
// keep-out (inside the range it keeps out of). The planner's slack e is
// one per stage and vehicle, at least each of them.
double largest_violation(const Scenario& s, int u, const Eigen::Vector3d& p, double t,
                         const std::vector<JammerPosition>& jammers) {
  const UavSpec& uav = s.uavs[u];
  double e = 0;
  for (size_t k = 0; k < s.threats.size(); ++k) {
    const Threat& threat = s.threats[k];
    if (!threat.active_at(t)) continue;
    if (threat.kind == ThreatKind::kMountain) {
      const double bound = threat.height + s.safety.terrain_clearance;
      e = std::max(e, footprint_indicator(threat, s.safety.terrain_buffer, p.x(), p.y()).value - p.z() / bound);
    } else if (threat.kind == ThreatKind::kRadar) {
      const bool own_target = uav.role == Role::kRadarJammer && works_against(uav, threat.id);
      const double range =
          own_target ? threat.jammed_range : radar_effective_range(s, static_cast<int>(k), p, jammers);
      if (range > 0) e = std::max(e, 1 - (p - threat.position).squaredNorm() / (range * range));
    }
  }
  return e;
}

// Σ over the active missile sites within their range + 1 km of the smooth
// exposure the planner weighs (formation_terms.h), shielded by the site's
// first live jammer of the step.
double exposure_sum(const Scenario& s, int u, const Eigen::Vector3d& p, double t,
                    const std::vector<TrajectoryRow>& step) {
  const UavSpec& uav = s.uavs[u];
  double sum = 0;
  for (const Threat& threat : s.threats) {
    if (threat.kind != ThreatKind::kMissile || !threat.active_at(t)) continue;
    if (uav.role == Role::kMissileJammer && works_against(uav, threat.id)) continue;
    if ((p - threat.position).norm() > threat.range + 1000.0) continue;
    ExposureTerm term = site_exposure_term(threat);
    // The first live jammer of this site in the scenario's order.
    for (const UavSpec& candidate : s.uavs) {
      if (candidate.role != Role::kMissileJammer || !works_against(candidate, threat.id)) continue;
      const auto row = std::find_if(step.begin(), step.end(),
                                    [&](const TrajectoryRow& other) { return other.id == candidate.id && other.alive; });
      if (row == step.end()) continue;
      term.has_jammer = true;
      term.jammer = row->p;
      break;
    }
    sum += detail::exposure(term, p).value;
  }
  return sum;
}

}  // namespace

StageCost stage_cost(const Scenario& s, int u, const TrajectoryRow& r, double t,
                     const std::vector<TrajectoryRow>& step, const std::vector<JammerPosition>& jammers) {
  const CostWeights& w = s.weights;
  const double omega = s.uavs[u].weight;
  StageCost c;
  c.tracking = omega * w.tracking * (r.p - reference_position(s, s.uavs[u], t)).squaredNorm();
  c.speed = omega * w.speed * r.v * r.v;
  c.turn = omega * w.turn * r.omega * r.omega;
  c.climb = omega * w.climb * r.vz * r.vz;
  // As the planner prices it: flat below half of v_min (formation_problem.cpp).
  const double v = std::max(r.v, 0.5 * s.limits.v_min);
  if (w.energy > 0) c.energy = omega * w.energy * (s.energy.c1 * v * v * v + s.energy.c2 / v) * s.time.dt;
  c.slack = omega * w.threat_violation * largest_violation(s, u, r.p, t, jammers);
  c.missile_exposure = omega * w.missile_exposure * exposure_sum(s, u, r.p, t, step);
  return c;
}

}  // namespace formation::model
