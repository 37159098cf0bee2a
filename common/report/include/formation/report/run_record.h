#pragma once
// A finished run as its output directory holds it: what formation_report
// draws. Read from the files alone (docs/report.md lists them), so a run of
// last month can be looked at again with today's tools.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/model/metrics.h"
#include "formation/model/scenario_timeline.h"
#include "formation/mission/fault_state.h"

namespace formation::report {

// A file of the directory is missing or malformed; what() names it.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One line of connectivity.csv.
struct ConnectivityRow {
  double t = 0;
  int edges = 0, components = 0, link_breaks = 0;
  double lambda2 = 0;
};

struct RunRecord {
  std::string dir;
  model::ScenarioTimeline timeline{model::Scenario{}};  // scenario.yaml + threats.json
  std::vector<model::TrajectoryRow> rows;               // trajectory.csv
  std::vector<ConnectivityRow> connectivity;            // connectivity.csv
  std::vector<mission::MissionEvent> events;           // events.csv
  nlohmann::json results;                               // results.json
  std::vector<double> solve_ms;                         // solver.csv
};

// Throws ReportError naming the first file that is missing or malformed.
RunRecord read_run(const std::string& out_dir);

}  // namespace formation::report
