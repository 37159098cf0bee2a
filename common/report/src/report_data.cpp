// What report.html draws, from a run's record. The page only draws: every
// figure here comes from the model's geometry (step_figures.h), so the
// pictures and results.json agree by construction.

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>
#include <set>

#include "formation/model/communication_graph.h"
#include "formation/model/step_figures.h"
#include "formation/report/report.h"

namespace formation::report {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Rounded to a centimetre (or 4 digits for small values): the page needs no
// more, and the file stays small for long, large missions.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

}  // namespace

int role_index(model::Role r) {
  switch (r) {
    case model::Role::kReconnaissance: return 0;
    case model::Role::kRadarJammer: return 1;
    case model::Role::kMissileJammer: return 2;
  }
  return 0;
}

json map_threat(const model::Threat& t) {
  json j = {{"id", t.id}, {"kind", model::to_string(t.kind)}, {"appear", t.appear_at}};
  j["disappear"] = t.disappear_at >= 1e299 ? json(nullptr) : json(t.disappear_at);
  if (t.kind == model::ThreatKind::kMountain) {
    json polygon = json::array();
    const double step = 2.0 * kPi / t.sides;
    // Vertices of the footprint threat_geometry.cpp tests against.
    for (int k = 0; k < t.sides; ++k) {
      const double a = t.rotation_deg * kPi / 180.0 + k * step;
      polygon.push_back({cm(t.center.x() + t.radius * std::cos(a)), cm(t.center.y() + t.radius * std::sin(a))});
    }
    j["polygon"] = polygon;
    j["x"] = t.center.x();
    j["y"] = t.center.y();
    j["height"] = t.height;
  } else {
    j["x"] = t.position.x();
    j["y"] = t.position.y();
    j["z"] = t.position.z();
    j["range"] = t.range;
    if (t.kind == model::ThreatKind::kRadar) j["jammed_range"] = t.jammed_range;
  }
  return j;
}

namespace {

// Event markers on the map: the UAVs a kill, cut, restore or loss names, at
// their positions at that time; reconfigurations at the formation's centre.
json markers_of(const RunRecord& run, const std::map<double, std::map<int, Eigen::Vector3d>>& where) {
  json out = json::array();
  const std::regex verb(R"((kill_uav|kill|cut_link|cut|restore_link|restore|lost|rejoin)((\s+\d+)+))");
  for (const auto& e : run.events) {
    if (e.outcome.rfind("refused", 0) == 0) continue;
    // The positions of the nearest logged step at or before the event.
    auto it = where.upper_bound(e.t + 1e-9);
    if (it == where.begin()) continue;
    --it;
    const auto& at = it->second;  // the alive UAVs' positions at that step
    std::string kind;
    std::vector<int> ids;
    std::smatch m;
    if (e.source == "reconfiguration") {
      kind = "reconfiguration";
    } else if (std::regex_search(e.command, m, verb)) {
      kind = m[1].str();
      if (kind == "kill_uav") kind = "kill";
      if (kind == "cut_link") kind = "cut";
      if (kind == "restore_link") kind = "restore";
      std::istringstream numbers(m[2].str());
      for (int id; numbers >> id;) ids.push_back(id);
    } else {
      continue;
    }
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    int n = 0;
    if (ids.empty()) {
      for (const auto& [id, q] : at) p += q, ++n;
    } else {
      // Each named UAV where it last flew alive at or before the event: a
      // UAV killed at this step has no alive row of it any more.
      for (int id : ids)
        for (auto back = std::make_reverse_iterator(std::next(it)); back != where.rend(); ++back)
          if (const auto q = back->second.find(id); q != back->second.end()) {
            p += q->second, ++n;
            break;
          }
    }
    if (n == 0) continue;
    p /= n;
    out.push_back({{"t", e.t}, {"kind", kind}, {"x", cm(p.x())}, {"y", cm(p.y())}, {"label", e.command}});
  }
  return out;
}

// Log-spaced bins between the fastest and the slowest solve.
json histogram(const std::vector<double>& v) {
  json out = {{"edges", json::array()}, {"counts", json::array()}};
  if (v.empty()) return out;
  const double lo = std::max(1e-3, *std::min_element(v.begin(), v.end()));
  const double hi = std::max(lo * 1.01, *std::max_element(v.begin(), v.end()));
  const int bins = 40;
  std::vector<int> counts(bins, 0);
  const double span = std::log10(hi) - std::log10(lo);
  for (double x : v) {
    const double f = (std::log10(std::max(x, lo)) - std::log10(lo)) / span;
    ++counts[std::clamp(static_cast<int>(f * bins), 0, bins - 1)];
  }
  for (int k = 0; k <= bins; ++k) out["edges"].push_back(std::pow(10.0, std::log10(lo) + span * k / bins));
  out["counts"] = counts;
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const auto q = [&](double p) { return sorted[static_cast<size_t>(p * (sorted.size() - 1))]; };
  out["median"] = q(0.5);
  out["p99"] = q(0.99);
  out["max"] = sorted.back();
  out["solves"] = sorted.size();
  return out;
}

// The page's per-step series: one entry per step, and per UAV one entry per
// step (null where the UAV has no row).
struct StepSeries {
  explicit StepSeries(size_t n_uavs)
      : x(n_uavs, json::array()), y(x), z(x), psi(x), terrain(x), role(x), detected(x), exposed(x) {}

  // Step f of `rows` (that step's trajectory rows), UAV id -> column in `column`.
  void add(const model::Scenario& s, const model::StepFigures& f, const std::vector<model::TrajectoryRow>& rows,
           const std::map<int, size_t>& column, const ConnectivityRow* connectivity) {
    t.push_back(f.t);
    min_sep.push_back(finite_or_null(cm(f.min_separation)));
    backbone_max.push_back(cm(f.longest_backbone));
    std::vector<bool> seen(x.size(), false);
    std::vector<Eigen::Vector3d> p;
    std::vector<bool> alive;
    for (size_t r = 0; r < rows.size(); ++r) {
      const size_t c = column.at(rows[r].id);
      seen[c] = true;
      x[c].push_back(cm(rows[r].p.x()));
      y[c].push_back(cm(rows[r].p.y()));
      z[c].push_back(cm(rows[r].p.z()));
      psi[c].push_back(std::round(rows[r].psi * 1e4) / 1e4);
      role[c].push_back(rows[r].alive ? role_index(rows[r].role) : -1);
      terrain[c].push_back(f.uavs[r].terrain);
      detected[c].push_back(f.uavs[r].detected ? 1 : 0);
      exposed[c].push_back(f.uavs[r].exposed ? 1 : 0);
      p.push_back(rows[r].p);
      alive.push_back(rows[r].alive);
      if (rows[r].alive) where[f.t][rows[r].id] = rows[r].p;
    }
    for (size_t c = 0; c < x.size(); ++c)
      if (!seen[c])
        for (auto* a : {&x, &y, &z, &psi, &role, &terrain, &detected, &exposed}) (*a)[c].push_back(nullptr);
    json links = json::array();
    for (const auto& l : model::backbone_links(p, model::links_in_range(p, alive, s.safety.comm_range)))
      links.push_back({rows[l.a].id, rows[l.b].id});
    backbone.push_back(links);
    json sec = json::array();
    for (const auto& q : f.sectors)
      sec.push_back({q.jammer, q.threat, cm(q.site.x()), cm(q.site.y()), q.bearing, q.half_angle, cm(q.inner),
                     cm(q.outer)});
    sectors.push_back(sec);
    lambda2.push_back(connectivity ? json(connectivity->lambda2) : json(nullptr));
    components.push_back(connectivity ? json(connectivity->components) : json(nullptr));
    edges.push_back(connectivity ? json(connectivity->edges) : json(nullptr));
  }

  void write_to(json& data) const {
    data["t"] = t;
    json per = json::object();
    for (const auto& [name, a] : std::map<std::string, const std::vector<json>*>{{"x", &x},
                                                                              {"y", &y},
                                                                              {"z", &z},
                                                                              {"psi", &psi},
                                                                              {"role", &role},
                                                                              {"terrain", &terrain},
                                                                              {"detected", &detected},
                                                                              {"exposed", &exposed}})
      per[name] = *a;
    data["per_uav"] = per;
    data["min_separation"] = min_sep;
    data["longest_backbone"] = backbone_max;
    data["backbone"] = backbone;
    data["sectors"] = sectors;
    data["lambda2"] = lambda2;
    data["components"] = components;
    data["edges"] = edges;
  }

  std::vector<json> x, y, z, psi, terrain, role, detected, exposed;
  json t = json::array(), min_sep = json::array(), backbone_max = json::array(), backbone = json::array(),
       sectors = json::array(), lambda2 = json::array(), components = json::array(), edges = json::array();
  std::map<double, std::map<int, Eigen::Vector3d>> where;  // the alive UAVs' positions by time (markers)
};

// Every version of the threat map, the first one from the start (null).
json threat_versions_of(const RunRecord& run) {
  json versions = json::array();
  bool first = true;
  for (const auto& [from, version] : run.timeline.versions()) {
    json threats = json::array();
    for (const auto& threat : version.threats) threats.push_back(map_threat(threat));
    versions.push_back({{"from", first ? json(nullptr) : json(from)}, {"threats", threats}});
    first = false;
  }
  return versions;
}

}  // namespace

json report_data(const RunRecord& run) {
  const model::Scenario& s = run.timeline.initial();
  const auto steps = model::step_figures(run.timeline, run.rows);
  const auto by_step = model::group_by_step(run.rows);
  json data;
  data["scenario"] = s.name;
  data["results"] = run.results;
  data["limits"] = {{"dt", s.time.dt},
                    {"d_min", s.safety.d_min},
                    {"comm_range", s.safety.comm_range},
                    {"link_limit", s.safety.link_limit()},
                    {"terrain_clearance", s.safety.terrain_clearance}};
  json uavs = json::array();
  std::map<int, size_t> column;  // UAV id -> index in the per-UAV arrays
  for (const auto& u : s.uavs) {
    column[u.id] = uavs.size();
    uavs.push_back({{"id", u.id}, {"role", role_index(u.role)}});
  }
  data["uavs"] = uavs;
  if (s.origin)
    data["origin"] = {{"latitude_deg", s.origin->latitude_deg},
                      {"longitude_deg", s.origin->longitude_deg},
                      {"altitude_m", s.origin->altitude_m}};
  std::map<long long, ConnectivityRow> connectivity;
  const auto key = [&](double time) { return std::llround(time / s.time.dt); };
  for (const auto& c : run.connectivity) connectivity[key(c.t)] = c;
  StepSeries series(s.uavs.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    const auto c = connectivity.find(key(steps[i].t));
    series.add(s, steps[i], by_step[i], column, c == connectivity.end() ? nullptr : &c->second);
  }
  series.write_to(data);
  data["threat_versions"] = threat_versions_of(run);
  json events = json::array();
  for (const auto& e : run.events)
    events.push_back({{"t", e.t}, {"step", e.step}, {"source", e.source}, {"command", e.command}, {"outcome", e.outcome}});
  data["events"] = events;
  data["markers"] = markers_of(run, series.where);
  data["solve_ms"] = histogram(run.solve_ms);
  return data;
}

}  // namespace formation::report
