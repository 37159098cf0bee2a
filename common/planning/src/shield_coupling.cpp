#include "formation/planning/shield_coupling.h"

#include "formation/model/threat_geometry.h"

namespace formation::planning {

namespace {
bool jams(const model::UavSpec& uav, const model::Threat& site) {
  return uav.role == model::Role::kMissileJammer && model::works_against(uav, site.id);
}
}  // namespace

int shielding_jammer(const model::Scenario& s, const model::Threat& site, const std::vector<model::VehicleState>& states) {
  for (size_t j = 0; j < s.uavs.size(); ++j)
    if (jams(s.uavs[j], site) && states[j].alive) return static_cast<int>(j);
  return -1;
}

void shield_at_plans(std::vector<model::ExposureTerm>& terms, const std::vector<model::Plan>& plans,
                     const std::vector<model::VehicleState>& states, double dt) {
  for (model::ExposureTerm& term : terms)
    if (term.has_jammer && term.jammer_vehicle < 0)
      term.jammer = model::planned_position(plans[term.jammer_uav], term.stage, states[term.jammer_uav], dt);
}

std::vector<model::ExposureTerm> beneficiary_terms(const model::Scenario& s, int jammer, int u,
                                                   const model::Plan& step_plan, const model::Plan& plan,
                                                   const std::vector<model::VehicleState>& states, double t) {
  std::vector<model::ExposureTerm> out;
  const double dt = s.time.dt;
  if (!states[u].alive) return out;
  for (const model::Threat& site : s.threats) {
    if (site.kind != model::ThreatKind::kMissile || jams(s.uavs[u], site)) continue;
    if (shielding_jammer(s, site, states) != jammer) continue;
    for (int k = 0; k < s.time.horizon; ++k) {
      if (!site.active_at(t + (k + 1) * dt)) continue;
      // The beneficiary's own builder keeps a term within range + 1 km.
      const Eigen::Vector3d prev = model::planned_position(step_plan, k, states[u], dt);
      if ((prev - site.position).norm() > site.range + 1000.0) continue;
      model::ExposureTerm term = model::site_exposure_term(site);
      term.stage = k;
      term.vehicle = -1;
      term.exposed = model::planned_position(plan, k, states[u], dt);
      term.weight = s.uavs[u].weight;
      term.has_jammer = true;
      term.jammer_uav = jammer;
      term.jammer_vehicle = 0;
      out.push_back(term);
    }
  }
  return out;
}

}  // namespace formation::planning
