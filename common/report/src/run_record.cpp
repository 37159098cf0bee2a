#include "formation/report/run_record.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formation/model/flight_record.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_file.h"

namespace formation::report {

namespace {

namespace fs = std::filesystem;

std::string need(const fs::path& dir, const char* name) {
  const fs::path p = dir / name;
  if (!fs::is_regular_file(p))
    throw ReportError(p.string() + ": missing (a run writes it; is " + dir.string() + " a run's output directory?)");
  return p.string();
}

std::vector<std::string> lines_of(const std::string& path, const std::string& header) {
  std::ifstream in(path);
  if (!in) throw ReportError(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw ReportError(path + ": expected the header '" + header + "', got '" + line + "'");
  std::vector<std::string> out;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

double number(const std::string& path, size_t line, const std::string& cell) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != cell.size() || cell.empty() || !std::isfinite(v))
    throw ReportError(path + ": line " + std::to_string(line) + ": '" + cell + "' is not a number");
  return v;
}

std::vector<ConnectivityRow> read_connectivity(const std::string& path) {
  std::vector<ConnectivityRow> out;
  size_t number_of_line = 1;
  for (const auto& line : lines_of(path, "t,edges,components,lambda2,link_breaks")) {
    ++number_of_line;
    const auto cells = model::csv_cells(line);
    if (cells.size() != 5)
      throw ReportError(path + ": line " + std::to_string(number_of_line) + ": expected 5 cells, got " +
                        std::to_string(cells.size()));
    ConnectivityRow r;
    r.t = number(path, number_of_line, cells[0]);
    r.edges = static_cast<int>(number(path, number_of_line, cells[1]));
    r.components = static_cast<int>(number(path, number_of_line, cells[2]));
    r.lambda2 = number(path, number_of_line, cells[3]);
    r.link_breaks = static_cast<int>(number(path, number_of_line, cells[4]));
    out.push_back(r);
  }
  return out;
}

}  // namespace

RunRecord read_run(const std::string& out_dir) {
  const fs::path dir(out_dir);
  if (!fs::is_directory(dir)) throw ReportError(out_dir + ": not a directory");
  RunRecord run;
  run.dir = out_dir;
  model::Scenario scenario;
  const std::string scenario_path = need(dir, "scenario.yaml");
  try {
    scenario = model::load_scenario(scenario_path);
  } catch (const model::ScenarioError& e) {
    throw ReportError(e.what());
  }
  try {
    run.timeline = model::read_threat_timeline(need(dir, "threats.json"), scenario);
    run.rows = model::read_trajectory_csv(need(dir, "trajectory.csv"));
    run.solve_ms = model::read_solver_csv(need(dir, "solver.csv"));
  } catch (const ReportError&) {
    throw;
  } catch (const std::exception& e) {
    throw ReportError(e.what());
  }
  if (run.rows.empty()) throw ReportError((dir / "trajectory.csv").string() + ": no rows (the run flew no step)");
  for (const auto& r : run.rows)
    if (scenario.uav_index(r.id) < 0)
      throw ReportError((dir / "trajectory.csv").string() + ": UAV " + std::to_string(r.id) +
                        " is not in scenario.yaml");
  run.connectivity = read_connectivity(need(dir, "connectivity.csv"));
  try {
    run.events = mission::read_events_csv(need(dir, "events.csv"));
  } catch (const std::runtime_error& e) {
    throw ReportError(e.what());
  }
  const std::string results = need(dir, "results.json");
  std::ifstream in(results);
  try {
    run.results = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ReportError(results + ": not JSON (" + std::string(e.what()) + ")");
  }
  if (!run.results.is_object()) throw ReportError(results + ": expected a JSON object");
  return run;
}

}  // namespace formation::report
