#include "formation/model/metrics.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "formation/model/communication_graph.h"
#include "formation/model/threat_geometry.h"

namespace formation::model {

namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

MissionResults::RoundsPerStep rounds_per_step(const std::vector<TrajectoryRow>& rows) {
  std::vector<int> rounds;
  for (const auto& r : rows)
    if (r.rounds > 0) rounds.push_back(r.rounds);
  MissionResults::RoundsPerStep out;
  if (rounds.empty()) return out;
  std::sort(rounds.begin(), rounds.end());
  out.samples = static_cast<long long>(rounds.size());
  double sum = 0;
  for (int r : rounds) sum += r;
  out.mean = sum / rounds.size();
  // The smallest count that at least 99 % of the UAV-steps do not exceed.
  out.p99 = rounds[static_cast<size_t>(std::ceil(0.99 * rounds.size())) - 1];
  out.max = rounds.back();
  return out;
}

nlohmann::json per_uav_json(const PerUav& p) {
  nlohmann::json per = nlohmann::json::object();
  for (const auto& [id, value] : p.per_uav) per[std::to_string(id)] = value;
  return {{"overall", p.overall}, {"per_uav", per}};
}
}  // namespace

nlohmann::json MissionResults::to_json() const {
  return {{"scenario", scenario},
          {"policy", policy},
          {"shield", shield},
          {"steps", steps},
          {"sim_time_s", sim_time_s},
          {"wall_s", wall_s},
          {"p_r", per_uav_json(p_r)},
          {"p_m", per_uav_json(p_m)},
          {"energy_j", energy_j},
          {"effort", effort},
          {"tracking_effort", tracking_effort},
          {"cost",
           {{"total", cost.total()},
            {"tracking", cost.tracking},
            {"speed", cost.speed},
            {"turn", cost.turn},
            {"climb", cost.climb},
            {"energy", cost.energy},
            {"slack", cost.slack},
            {"missile_exposure", cost.missile_exposure}}},
          {"min_separation_m", min_separation_m},
          {"collisions", collisions},
          {"terrain_clearance_min_m", terrain_clearance_min_m},
          {"connected_fraction", connected_fraction},
          {"disconnected_steps", disconnected_steps},
          {"terrain_incursions", terrain_incursions},
          {"lambda2_min", lambda2_min},
          {"link_breaks", link_breaks},
          {"tracking_rms_m", tracking_rms_m},
          {"solver",
           {{"median_ms", percentile(solver.solve_ms, 0.5)},
            {"p99_ms", percentile(solver.solve_ms, 0.99)},
            {"solves", solver.solve_ms.size()},
            {"max_iter_hits", solver.max_iter_hits},
            {"failures", solver.failures}}},
          {"rounds_per_step",
           {{"agent_steps", rounds_per_step.samples},
            {"mean", rounds_per_step.mean},
            {"p99", rounds_per_step.p99},
            {"max", rounds_per_step.max}}},
          {"safety", safety.to_json()}};
}

std::vector<std::vector<TrajectoryRow>> group_by_step(const std::vector<TrajectoryRow>& rows) {
  std::vector<TrajectoryRow> sorted = rows;
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.t < b.t || (a.t == b.t && a.id < b.id);
  });
  std::vector<std::vector<TrajectoryRow>> out;
  for (const auto& r : sorted) {
    if (out.empty() || std::abs(out.back().front().t - r.t) > 1e-9) out.emplace_back();
    out.back().push_back(r);
  }
  return out;
}


std::vector<ConnectivitySample> connectivity_series(const Scenario& s,
                                                    const std::vector<TrajectoryRow>& rows) {
  std::vector<ConnectivitySample> out;
  std::set<std::pair<int, int>> previous;
  bool first = true;
  for (const auto& step : group_by_step(rows)) {
    std::vector<Eigen::Vector3d> p;
    std::vector<bool> alive;
    for (const auto& r : step) {
      p.push_back(r.p);
      alive.push_back(r.alive);
    }
    const auto links = links_in_range(p, alive, s.safety.comm_range);
    ConnectivitySample sample;
    sample.t = step.front().t;
    sample.edges = static_cast<int>(links.size());
    sample.components = connected_components(static_cast<int>(p.size()), alive, links);
    sample.lambda2 = algebraic_connectivity(static_cast<int>(p.size()), alive, links);
    std::set<std::pair<int, int>> now;
    std::set<int> alive_ids;
    for (const auto& r : step)
      if (r.alive) alive_ids.insert(r.id);
    for (const auto& l : links) {
      const int a = std::min(step[l.a].id, step[l.b].id), b = std::max(step[l.a].id, step[l.b].id);
      now.insert({a, b});
      sample.links.push_back({a, b});
    }
    if (!first)
      for (const auto& e : previous)
        if (!now.count(e) && alive_ids.count(e.first) && alive_ids.count(e.second)) ++sample.link_breaks;
    previous = now;
    first = false;
    out.push_back(sample);
  }
  return out;
}

Scenario as_flown(const Scenario& version, const std::vector<TrajectoryRow>& step) {
  Scenario s = version;
  bool recorded = false, reconfigured = false;
  for (const auto& r : step) recorded = recorded || r.epoch >= 0, reconfigured = reconfigured || r.epoch > 0;
  if (!recorded) return s;
  std::set<int> present;
  for (const auto& r : step) {
    const int u = s.uav_index(r.id);
    if (u < 0 || r.epoch < 0) continue;
    present.insert(r.id);
    s.uavs[u].member = r.member;
    s.uavs[u].slot = r.slot;
    s.uavs[u].targets = r.targets;
  }
  if (reconfigured)
    for (auto& uav : s.uavs)
      if (!present.count(uav.id)) uav.member = false;
  return s;
}

MissionResults compute_results(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                               const SolverStats& solver, double wall_s, const std::string& policy) {
  return compute_results(ScenarioTimeline(s), rows, solver, wall_s, policy);
}

MissionResults compute_results(const ScenarioTimeline& timeline, const std::vector<TrajectoryRow>& rows,
                               const SolverStats& solver, double wall_s, const std::string& policy) {
  // Time grid, UAVs, weights and margins never change at run time; threats may.
  const Scenario& s0 = timeline.initial();
  MissionResults res;
  res.scenario = s0.name;
  res.policy = policy;
  res.shield = s0.shield == ShieldModel::kCoupled ? "coupled" : "frozen";
  res.wall_s = wall_s;
  res.solver = solver;
  res.rounds_per_step = rounds_per_step(rows);
  const auto steps = group_by_step(rows);
  res.steps = static_cast<int>(steps.size());
  res.sim_time_s = res.steps * s0.time.dt;
  res.min_separation_m = std::numeric_limits<double>::infinity();
  res.terrain_clearance_min_m = std::numeric_limits<double>::infinity();
  std::map<int, int> alive_steps, detected, exposed;
  for (const auto& uav : s0.uavs) alive_steps[uav.id] = detected[uav.id] = exposed[uav.id] = 0;
  double tracking_sq = 0;
  int tracking_n = 0;
  for (const auto& step : steps) {
    const double t = step.front().t;
    const Scenario s = as_flown(timeline.at(t), step);
    const auto jammers = jammers_of(s, step);
    for (size_t a = 0; a < step.size(); ++a) {
      const TrajectoryRow& r = step[a];
      if (!r.alive) continue;
      const int u = s.uav_index(r.id);
      if (u < 0) continue;
      ++alive_steps[r.id];
      bool seen = false, hit = false;
      for (size_t k = 0; k < s.threats.size(); ++k) {
        seen = seen || radar_detects(s, static_cast<int>(k), r.p, t, jammers);
        hit = hit || missile_exposed(s, static_cast<int>(k), r.p, t, jammers);
      }
      detected[r.id] += seen;
      exposed[r.id] += hit;
      const double stage_energy = (s.energy.c1 * r.v * r.v * r.v + s.energy.c2 / r.v) * s.time.dt;
      res.energy_j += stage_energy;
      const double effort = s.weights.speed * r.v * r.v + s.weights.turn * r.omega * r.omega +
                            s.weights.climb * r.vz * r.vz + s.weights.energy * stage_energy;
      res.effort += effort;
      const double err2 = (r.p - reference_position(s, s.uavs[u], t)).squaredNorm();
      tracking_sq += err2;
      ++tracking_n;
      res.tracking_effort += s.uavs[u].weight * (s.weights.tracking * err2 + effort);
      res.cost += stage_cost(s, u, r, t, step, jammers);
      const double clearance = r.p.z() - terrain_height(s, r.p.x(), r.p.y(), t);
      res.terrain_clearance_min_m = std::min(res.terrain_clearance_min_m, clearance);
      if (clearance < 0) ++res.terrain_incursions;
      else if (clearance < s.safety.terrain_clearance) ++res.clearance_margin_shortfalls;
      for (size_t b = a + 1; b < step.size(); ++b) {
        if (!step[b].alive) continue;
        const double d = (r.p - step[b].p).norm();
        res.min_separation_m = std::min(res.min_separation_m, d);
        if (d < s.safety.d_min) ++res.collisions;
      }
    }
  }
  double total_alive = 0, total_detected = 0, total_exposed = 0;
  for (const auto& [id, n] : alive_steps) {
    res.p_r.per_uav[id] = n ? double(detected[id]) / n : 0.0;
    res.p_m.per_uav[id] = n ? double(exposed[id]) / n : 0.0;
    total_alive += n;
    total_detected += detected[id];
    total_exposed += exposed[id];
  }
  res.p_r.overall = total_alive ? total_detected / total_alive : 0.0;
  res.p_m.overall = total_alive ? total_exposed / total_alive : 0.0;
  res.tracking_rms_m = tracking_n ? std::sqrt(tracking_sq / tracking_n) : 0.0;
  const auto series = connectivity_series(s0, rows);
  int connected = 0;
  res.lambda2_min = series.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const auto& c : series) {
    connected += c.components <= 1;
    res.lambda2_min = std::min(res.lambda2_min, c.lambda2);
    res.link_breaks += c.link_breaks;
  }
  res.connected_fraction = series.empty() ? 0.0 : double(connected) / series.size();
  res.disconnected_steps = static_cast<int>(series.size()) - connected;
  if (!std::isfinite(res.min_separation_m)) res.min_separation_m = 0;
  if (!std::isfinite(res.terrain_clearance_min_m)) res.terrain_clearance_min_m = 0;
  res.safety = judge_safety({s0.safety.d_min, res.min_separation_m, res.collisions, res.terrain_clearance_min_m,
                             res.terrain_incursions, res.connected_fraction, res.disconnected_steps,
                             res.solver.failures, res.clearance_margin_shortfalls});
  return res;
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  // What failed, named by the file the caller asked for; the partial file
  // is removed, so a failed write leaves the previous file or none.
  const auto fail = [&](const std::string& what) {
    const int error = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + what + (error ? std::string(": ") + std::strerror(error) : ""));
  };
  errno = 0;
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) fail("cannot create it");
    out << text;
    out.flush();
    if (!out) fail("write failed");
    out.close();
    if (out.fail()) fail("write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename " + tmp + " to it");
}

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

const char* trajectory_csv_header() {
  return "t,id,px,py,pz,psi,v,omega,vz,role,alive,epoch,member,slot_x,slot_y,slot_z,targets,rounds\n";
}

std::string trajectory_csv_line(const TrajectoryRow& r) {
  std::ostringstream out;
  out.precision(10);
  out << r.t << ',' << r.id << ',' << r.p.x() << ',' << r.p.y() << ',' << r.p.z() << ',' << r.psi << ',' << r.v
      << ',' << r.omega << ',' << r.vz << ',' << to_string(r.role) << ',' << (r.alive ? 1 : 0) << ',' << r.epoch
      << ',' << (r.member ? 1 : 0) << ',' << r.slot.x() << ',' << r.slot.y() << ',' << r.slot.z() << ',';
  // Threat ids are YAML scalars: they may hold commas, so the list is quoted.
  std::string targets;
  for (size_t k = 0; k < r.targets.size(); ++k) targets += (k ? "+" : "") + r.targets[k];
  out << csv_quoted(targets) << ',' << r.rounds << '\n';
  return out.str();
}

void write_trajectory_csv(const std::string& path, const std::vector<TrajectoryRow>& rows) {
  std::string text = trajectory_csv_header();
  for (const auto& r : rows) text += trajectory_csv_line(r);
  write_text_atomically(path, text);
}

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
      else if (ch == '"') quoted = false;
      else cells.back() += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      cells.emplace_back();
    } else if (ch != '\r') {
      cells.back() += ch;
    }
  }
  return cells;
}

std::vector<TrajectoryRow> read_trajectory_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  if (line.rfind("t,id,px,py,pz,psi,v,omega,vz,role,alive", 0) != 0)
    throw std::runtime_error(path + ": unexpected header '" + line + "'");
  std::vector<TrajectoryRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = csv_cells(line);
    if (cells.size() != 11 && cells.size() != 17 && cells.size() != 18)
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 11, 17 or 18 columns");
    try {
      TrajectoryRow r;
      r.t = std::stod(cells[0]);
      r.id = std::stoi(cells[1]);
      r.p = {std::stod(cells[2]), std::stod(cells[3]), std::stod(cells[4])};
      r.psi = std::stod(cells[5]);
      r.v = std::stod(cells[6]);
      r.omega = std::stod(cells[7]);
      r.vz = std::stod(cells[8]);
      const auto role = role_from_string(cells[9]);
      if (!role) throw std::invalid_argument("role");
      r.role = *role;
      r.alive = cells[10] == "1";
      if (cells.size() >= 17) {
        r.epoch = std::stoi(cells[11]);
        r.member = cells[12] == "1";
        r.slot = {std::stod(cells[13]), std::stod(cells[14]), std::stod(cells[15])};
        std::stringstream targets(cells[16]);
        for (std::string t; std::getline(targets, t, '+');)
          if (!t.empty()) r.targets.push_back(t);
      }
      if (cells.size() == 18) {
        r.rounds = std::stoi(cells[17]);
        if (r.rounds < 0) throw std::invalid_argument("rounds");
      }
      rows.push_back(r);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad value");
    }
  }
  return rows;
}

void write_connectivity_csv(const std::string& path, const std::vector<ConnectivitySample>& series) {
  std::ostringstream out;
  out.precision(10);
  out << "t,edges,components,lambda2,link_breaks\n";
  for (const auto& c : series)
    out << c.t << ',' << c.edges << ',' << c.components << ',' << c.lambda2 << ',' << c.link_breaks
        << '\n';
  write_text_atomically(path, out.str());
}

}  // namespace formation::model
