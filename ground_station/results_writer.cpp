// The results writer: trajectory.csv, connectivity.csv, events.csv,
// links.csv and results.json (the metrics of formation_reference, with the
// agents' figures summed: comms_totals.h), then what formation_report
// needs and report.html.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "clocks.h"
#include "comms_totals.h"
#include "formation/model/flight_record.h"
#include "formation/model/output_dir.h"
#include "formation/report/report.h"
#include "station.h"

namespace formation::ground_station {

nlohmann::json GroundStation::fault_figures() const {
  nlohmann::json outages = nlohmann::json::object(), late = nlohmann::json::object();
  for (const auto& [id, n] : outage_steps_) outages[std::to_string(id)] = n;
  for (const auto& [id, n] : late_rows_) late[std::to_string(id)] = n;
  return {{"reconfigure", faults_.reconfigures()},
          {"assignment_epoch", faults_.assignment().epoch},
          {"ever_lost_uavs", std::vector<int>(ever_lost_.begin(), ever_lost_.end())},
          {"outage_steps", outages},
          {"late_rows", late},
          {"rows_on_an_older_epoch", old_epoch_rows_},
          {"uncovered_threats", faults_.assignment().uncovered}};
}

void GroundStation::write_logs(const nlohmann::json& results) const {
  const std::filesystem::path out(opt_.out);
  // results.json first: it is small and it is the verdict, so a disk that
  // fills up while the logs are written still leaves it. A file that then
  // cannot be written is named in it ("output_error") and the run fails.
  const std::string verdict = (out / "results.json").string();
  model::write_text_atomically(verdict, results.dump(2) + "\n");
  try {
    write_logs_after_verdict();
  } catch (const std::exception& e) {
    nlohmann::json failed = results;
    failed["output_error"] = e.what();
    try {
      model::write_text_atomically(verdict, failed.dump(2) + "\n");
    } catch (const std::exception& again) {
      spdlog::error("{} (results.json keeps the verdict without saying so: {})", e.what(), again.what());
    }
    throw;
  }
}

void GroundStation::write_logs_after_verdict() const {
  const std::filesystem::path out(opt_.out);
  const model::Scenario& s0 = timeline_.initial();
  model::write_trajectory_csv((out / "trajectory.csv").string(), rows_);
  model::write_connectivity_csv((out / "connectivity.csv").string(), model::connectivity_series(s0, rows_));
  mission::write_events_csv((out / "events.csv").string(), events_);
  std::ostringstream links;
  links << "t,id,neighbour,distance\n";
  for (const auto& l : links_) links << l.t << "," << l.id << "," << l.neighbour << "," << l.distance << "\n";
  model::write_text_atomically((out / "links.csv").string(), links.str());
  // What formation_report needs besides the above, then the report itself.
  model::write_scenario_copy(opt_.out, opt_.scenario_text);
  model::write_threat_timeline((out / "threats.json").string(), timeline_);
  model::write_solver_csv((out / "solver.csv").string(), solver_.solve_ms);
  const auto report_start = Clock::now();
  const std::string report = report::write_report(opt_.out);
  spdlog::info("report {} written in {:.2f} s", report,
               std::chrono::duration<double>(Clock::now() - report_start).count());
}

bool GroundStation::write_results(int completed, double wall) {
  trajectory_journal_.close();
  event_journal_.close();
  // Late rows were appended after later steps: back into time order
  // (stable: a step's rows keep the file's order, late ones after).
  std::stable_sort(rows_.begin(), rows_.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  // The last reports carry each agent's cumulative counters.
  CommsTotals totals;
  for (const auto& [id, m] : last_) totals.add(m);
  // Per instance, one instance per UAV.
  const int deadline_misses = states_->deadline_misses();
  const model::Scenario& s0 = timeline_.initial();
  const model::MissionResults results = model::compute_results(timeline_, rows_, solver_, wall, "distributed");
  nlohmann::json json = results.to_json();
  json["planning"] = planning::to_json(totals.planning);
  json["comms"] = totals.comms_json(completed, rejected_ + node_.misattributed_samples(), node_.foreign_samples(),
                                      deadline_misses);
  json["comms"]["station_resends"] = resends_;
  json["step_time_ms"] = totals.step_time_json(completed);
  // (Of the steps this station collected: a resumed one's wall time began later.)
  json["real_time_factor"] = wall > 0 ? (completed - first_step_) * s0.time.dt / wall : 0.0;
  json["mode"] = opt_.realtime ? "realtime" : "lockstep";
  json["clocks"] = clock_figures(reports_.clock_samples(), opt_.max_clock_skew_ms);
  if (opt_.realtime && json["clocks"]["max_abs_offset_ms"].get<double>() > opt_.max_clock_skew_ms)
    spdlog::warn("a clock drifted beyond the limit during the mission: {}", json["clocks"].dump());
  // Real time: step k began at start_unix_s + k dt (system clock), so
  // wall-clock fault times (deploy/run-netns.sh) map onto steps.
  if (opt_.realtime) json["start_unix_s"] = static_cast<double>(epoch_ns_) * 1e-9;
  // SIGINT/SIGTERM: the steps flown so far are kept and said to be all.
  json["interrupted"] = interrupted_.load();
  json["lost_uavs"] = std::vector<int>(faults_.lost().begin(), faults_.lost().end());
  json["killed_uavs"] = std::vector<int>(faults_.killed().begin(), faults_.killed().end());
  json["faults"] = fault_figures();
  json["threat_map_changes"] = timeline_.changes();
  json["events"] = static_cast<int>(events_.size());
  // A station that took the mission back: from which step, and how many of
  // the rows its predecessor missed came from the reports sent again.
  if (resumed_) {
    int missing = 0;
    const int from = resumed_->from_step, to = resumed_->at_step;
    for (int step = from; step < to; ++step)
      for (const auto& uav : s0.uavs) missing += !logged_.count({step, uav.id}) && !faults_.killed().count(uav.id);
    json["resumed"] = {{"at_step", to},
                       {"from_step", from},
                       {"rows_before", resumed_->rows_at_start},
                       {"rows_recovered", resumed_->rows_recovered},
                       {"rows_still_missing", missing},
                       {"replay_commands", resumed_->asks}};
  }
  write_logs(json);
  const std::filesystem::path out(opt_.out);
  std::printf("%s (distributed, %s): %d steps in %.2f s wall (%.0fx real time); P_r %.3f, P_m %.3f, energy %.4g J, "
              "min separation %.1f m, connected %.3f\nresults: %s\n",
              s0.name.c_str(), opt_.realtime ? "realtime" : "lockstep", completed, wall,
              json["real_time_factor"].get<double>(), results.p_r.overall, results.p_m.overall, results.energy_j,
              results.min_separation_m, results.connected_fraction, (out / "results.json").string().c_str());
  std::printf("%s\n", results.safety.summary().c_str());
  if (!results.safety.ok) spdlog::info("{}", results.safety.summary());
  return results.safety.ok;
}

}  // namespace formation::ground_station
