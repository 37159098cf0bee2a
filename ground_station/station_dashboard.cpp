// The dashboard's feed: the scenario once, then every step collected.
#include "formation/model/step_figures.h"
#include "formation/report/report.h"
#include "station.h"

namespace formation::ground_station {

// What the dashboard's page needs once: names, limits, the map's extent.
nlohmann::json GroundStation::dashboard_scenario() const {
  const model::Scenario& s = timeline_.initial();
  nlohmann::json uavs = nlohmann::json::array(), bounds = nlohmann::json::array();
  for (const auto& u : s.uavs) {
    uavs.push_back({{"id", u.id}, {"role", report::role_index(u.role)}});
    bounds.push_back({u.position.x(), u.position.y()});
  }
  for (double t = 0; t <= s.time.duration; t += std::max(1.0, s.time.duration / 20)) {
    const Eigen::Vector3d p = s.leader.position_at(t);
    bounds.push_back({p.x(), p.y()});
  }
  for (const auto& th : s.threats) {
    const Eigen::Vector2d c = th.kind == model::ThreatKind::kMountain ? th.center : th.position.head<2>();
    const double r = th.kind == model::ThreatKind::kMountain ? th.radius : th.range;
    bounds.push_back({c.x() - r, c.y() - r});
    bounds.push_back({c.x() + r, c.y() + r});
  }
  return {{"name", s.name},
          {"mission", formation::dds::to_hex(opt_.mission)},
          {"domain", opt_.domain},
          {"mode", opt_.realtime ? "realtime" : "lockstep"},
          {"steps", s.time.steps()},
          {"dt", s.time.dt},
          {"limits", {{"d_min", s.safety.d_min}, {"comm_range", s.safety.comm_range},
                      {"link_limit", s.safety.link_limit()}}},
          {"uavs", uavs},
          {"bounds", bounds}};
}

std::vector<GroundStation::StepLink> GroundStation::step_links() const {
  const model::Scenario& s = timeline_.current();
  const double link_limit = s.safety.link_limit();
  std::vector<StepLink> links;
  for (size_t a = 0; a < step_rows_.size(); ++a)
    for (size_t b = a + 1; b < step_rows_.size(); ++b) {
      const auto &ra = step_rows_[a], &rb = step_rows_[b];
      if (!ra.alive || !rb.alive) continue;
      const double d = (ra.p - rb.p).norm();
      if (d > s.safety.comm_range) continue;
      links.push_back({a, b, faults_.radio().is_cut(ra.id, rb.id) ? "cut" : d > link_limit ? "stretched" : "ok"});
    }
  return links;
}

// The step just collected, for the page: positions, links and their
// state, the threats in force, jammed sectors, the latest events.
void GroundStation::publish_dashboard(int step, double t, Clock::time_point start, bool finished) {
  if (!dashboard_) return;
  const model::Scenario& s = timeline_.current();
  nlohmann::json uavs = nlohmann::json::array(), links = nlohmann::json::array(), threats = nlohmann::json::array(),
                 sectors = nlohmann::json::array(), events = nlohmann::json::array();
  int alive = 0;
  for (const auto& r : step_rows_) {
    uavs.push_back({{"id", r.id}, {"role", report::role_index(r.role)}, {"alive", r.alive},
                    {"x", r.p.x()}, {"y", r.p.y()}, {"z", r.p.z()}});
    alive += r.alive;
  }
  for (const StepLink& l : step_links())
    links.push_back({{"a", step_rows_[l.a].id}, {"b", step_rows_[l.b].id}, {"state", l.state}});
  for (const auto& th : s.threats)
    if (th.active_at(t)) threats.push_back(report::map_threat(th));
  if (!step_rows_.empty())
    for (const auto& f : model::step_figures(timeline_, step_rows_))
      for (const auto& q : f.sectors)
        sectors.push_back({q.jammer, q.threat, q.site.x(), q.site.y(), q.bearing, q.half_angle, q.inner, q.outer});
  for (size_t k = events_.size() > 30 ? events_.size() - 30 : 0; k < events_.size(); ++k)
    events.push_back({{"t", events_[k].t}, {"source", events_[k].source}, {"command", events_[k].command},
                      {"outcome", events_[k].outcome}});
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  dashboard_->publish({{"step", step},
                       // Real time: step k began at start_unix_s + k dt.
                       {"start_unix_s", opt_.realtime ? static_cast<double>(epoch_ns_) * 1e-9 : 0.0},
                       {"steps", timeline_.initial().time.steps()},
                       {"t", t},
                       {"real_time_factor", wall > 0 ? (step + 1) * s.time.dt / wall : 0.0},
                       {"alive", alive},
                       {"uavs_total", timeline_.initial().uavs.size()},
                       {"uavs", uavs},
                       {"links", links},
                       {"threats", threats},
                       {"sectors", sectors},
                       {"events", events},
                       {"finished", finished}});
}

}  // namespace formation::ground_station
