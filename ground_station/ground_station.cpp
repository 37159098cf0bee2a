// ground_station --scenario FILE --out DIR [--lockstep | --realtime]
//
// Publishes the threat map, drives simulated time in lockstep (or observes
// in real time), logs every UAV's reported state and the connectivity of
// the formation, and writes DIR/trajectory.csv, DIR/connectivity.csv and
// DIR/results.json with the metrics module of formation_reference.
// Exit codes: 0 done, 2 bad input, 1 failure (e.g. agents never appeared).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "formation/dds/node.h"
#include "formation/model/communication_graph.h"
#include "formation/model/metrics.h"
#include "formation/model/scenario.h"

namespace {

using namespace formation;
using Clock = std::chrono::steady_clock;
std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

struct Options {
  std::string scenario, out;
  bool realtime = false;
  int domain = 0;
  std::string qos = FORMATION_DEFAULT_QOS_FILE;
  int timeout_ms = 10000;
};

// Reports (round −1 states) and hellos, filled from the DDS threads.
class Inbox {
 public:
  void put(const msg::UavState& m) {
    std::lock_guard lock(mutex_);
    if (m.step() < 0) hello_.insert(m.id());
    else if (m.round() < 0) reports_[m.step()][m.id()] = m;
    changed_.notify_all();
  }
  template <class Pred>
  bool wait(Clock::time_point deadline, Pred pred) {
    std::unique_lock lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return pred() || g_interrupted; }) && !g_interrupted;
  }
  std::set<int> hello_;
  std::map<int, std::map<int, msg::UavState>> reports_;
  std::mutex mutex_;

 private:
  std::condition_variable changed_;
};

msg::Threat to_msg(const model::Threat& t, double time) {
  msg::Threat m;
  m.id(t.id);
  m.kind(model::to_string(t.kind));
  msg::Vec3 p;
  p.x(t.kind == model::ThreatKind::kMountain ? t.center.x() : t.position.x());
  p.y(t.kind == model::ThreatKind::kMountain ? t.center.y() : t.position.y());
  p.z(t.position.z());
  m.position(p);
  m.range(t.range);
  m.jammed_range(t.jammed_range);
  m.aperture_deg(t.aperture_deg);
  m.radius(t.radius);
  m.sides(t.sides);
  m.height(t.height);
  m.active(t.active_at(time));
  return m;
}

int run(const model::Scenario& s, const Options& opt) {
  // The inbox outlives the node: DDS threads write into it until the node is gone.
  Inbox inbox;
  unsigned long long rejected = 0;
  formation::dds::Node node("ground_station", opt.qos, opt.domain);
  auto commands = node.make_writer<msg::Command, msg::CommandPubSubType>(formation::dds::kCommandTopic, "latched_writer");
  auto threats = node.make_writer<msg::Threat, msg::ThreatPubSubType>(formation::dds::kThreatTopic, "latched_writer");
  auto connectivity = node.make_writer<msg::ConnectivityReport, msg::ConnectivityReportPubSubType>(
      formation::dds::kConnectivityTopic, "stream_writer");
  for (const auto& uav : s.uavs) {
    const int id = uav.id;
    node.make_reader<msg::UavState, msg::UavStatePubSubType>(
        formation::dds::state_topic(id), "stream_reader", [&inbox, &rejected, id](const msg::UavState& m) {
          const bool ok = m.id() == id && std::isfinite(m.position().x()) && std::isfinite(m.position().y()) &&
                          std::isfinite(m.position().z()) && std::isfinite(m.speed()) && m.speed() > 0;
          if (ok) inbox.put(m);
          else ++rejected;
        });
  }
  for (const auto& t : s.threats) threats->write(to_msg(t, 0.0));

  const auto start = Clock::now();
  const int n = static_cast<int>(s.uavs.size());
  int seq = 0;
  const auto command = [&](const std::string& kind, int step) {
    msg::Command c;
    c.seq(seq++);
    c.kind(kind);
    c.step(step);
    commands->write(c);
  };
  if (!opt.realtime) {
    if (!inbox.wait(Clock::now() + std::chrono::seconds(60),
                    [&] { return static_cast<int>(inbox.hello_.size()) == n; })) {
      std::cerr << "ground_station: only " << inbox.hello_.size() << " of " << n
                << " agents appeared within 60 s\n";
      command("stop", -1);
      return 1;
    }
  }
  std::vector<model::TrajectoryRow> rows;
  std::set<int> dead;
  model::SolverStats solver;
  const int steps = s.time.steps();
  std::vector<bool> was_active;
  for (const auto& t : s.threats) was_active.push_back(t.active_at(0.0));
  int completed = 0;
  for (int step = 0; step < steps && !g_interrupted; ++step) {
    const double t = step * s.time.dt;
    for (size_t i = 0; i < s.threats.size(); ++i)
      if (s.threats[i].active_at(t) != was_active[i]) {
        was_active[i] = s.threats[i].active_at(t);
        threats->write(to_msg(s.threats[i], t));
      }
    if (!opt.realtime) command("step", step);
    const auto timeout = opt.realtime ? std::chrono::milliseconds(static_cast<int>(s.time.dt * 1000) + opt.timeout_ms)
                                      : std::chrono::milliseconds(opt.timeout_ms);
    inbox.wait(Clock::now() + timeout, [&] {
      const auto it = inbox.reports_.find(step);
      return it != inbox.reports_.end() && static_cast<int>(it->second.size()) + static_cast<int>(dead.size()) >= n;
    });
    std::lock_guard lock(inbox.mutex_);
    const auto& reports = inbox.reports_[step];
    for (const auto& uav : s.uavs) {
      const auto it = reports.find(uav.id);
      if (it == reports.end()) {
        if (!dead.count(uav.id))
          std::cerr << "ground_station: UAV " << uav.id << " did not report step " << step << ", marked lost\n";
        dead.insert(uav.id);
        continue;
      }
      const msg::UavState& m = it->second;
      model::TrajectoryRow r;
      r.t = t;
      r.id = uav.id;
      r.p = {m.position().x(), m.position().y(), m.position().z()};
      r.psi = m.heading();
      r.v = m.speed();
      r.omega = m.omega();
      r.vz = m.vz();
      r.role = uav.role;
      r.alive = m.alive();
      rows.push_back(r);
      solver.solve_ms.push_back(m.solve_ms());
      if (m.solver_status() == 1) ++solver.max_iter_hits;
      if (m.solver_status() == 2) ++solver.failures;
    }
    completed = step + 1;
    // Connectivity of this step, for anyone who listens.
    std::vector<model::TrajectoryRow> now(rows.end() - std::min<size_t>(rows.size(), reports.size()), rows.end());
    const auto series = model::connectivity_series(s, now);
    if (!series.empty()) {
      msg::ConnectivityReport c;
      c.step(step);
      c.sim_time(t);
      for (const auto& [a, b] : series.back().links) {
        msg::Edge e;
        e.a(a);
        e.b(b);
        c.edges().push_back(e);
      }
      c.components(series.back().components);
      c.lambda2(series.back().lambda2);
      connectivity->write(c);
    }
    if (static_cast<int>(dead.size()) == n) break;
  }
  command("stop", -1);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  // Last reports carry each agent's message counters.
  unsigned long long sent = 0, received = 0, dropped = rejected;
  double age = 0;
  int counted = 0;
  {
    std::lock_guard lock(inbox.mutex_);
    std::map<int, msg::UavState> last;
    for (const auto& [step, reports] : inbox.reports_)
      for (const auto& [id, m] : reports) last[id] = m;
    for (const auto& [id, m] : last) {
      sent += m.sent();
      received += m.received();
      dropped += m.dropped();
      age += m.mean_age_s();
      ++counted;
    }
  }
  model::MissionResults results = model::compute_results(s, rows, solver, wall, "distributed");
  nlohmann::json json = results.to_json();
  json["comms"] = {{"messages_sent", sent},
                   {"messages_received", received},
                   {"messages_dropped", dropped},
                   {"mean_age_s", counted ? age / counted : 0.0}};
  json["mode"] = opt.realtime ? "realtime" : "lockstep";
  json["lost_uavs"] = std::vector<int>(dead.begin(), dead.end());
  const std::filesystem::path out(opt.out);
  model::write_trajectory_csv((out / "trajectory.csv").string(), rows);
  model::write_connectivity_csv((out / "connectivity.csv").string(), model::connectivity_series(s, rows));
  model::write_text_atomically((out / "results.json").string(), json.dump(2) + "\n");
  std::printf("%s (distributed, %s): %d steps in %.2f s wall; P_r %.3f, P_m %.3f, energy %.4g J, "
              "min separation %.1f m, connected %.3f\nresults: %s\n",
              s.name.c_str(), opt.realtime ? "realtime" : "lockstep", completed, wall, results.p_r.overall,
              results.p_m.overall, results.energy_j, results.min_separation_m, results.connected_fraction,
              (out / "results.json").string().c_str());
  if (g_interrupted) return 130;
  return completed == steps && dead.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground station: threats, lockstep clock, connectivity and trajectory logs"};
  Options opt;
  bool lockstep = false;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--out", opt.out, "output directory")->required();
  auto* ls = app.add_flag("--lockstep", lockstep, "drive simulated time (default)");
  app.add_flag("--realtime", opt.realtime, "agents run on the wall clock; only observe")->excludes(ls);
  app.add_option("--domain", opt.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--qos", opt.qos, "QoS profiles XML")->check(CLI::ExistingFile);
  app.add_option("--timeout-ms", opt.timeout_ms, "wait per step for the agents' reports")->check(CLI::Range(1, 600000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  model::Scenario scenario;
  try {
    scenario = model::load_scenario(opt.scenario);
  } catch (const model::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    std::filesystem::create_directories(opt.out);
    return run(scenario, opt);
  } catch (const std::exception& e) {
    std::cerr << "ground_station: error: " << e.what() << "\n";
    return 1;
  }
}
