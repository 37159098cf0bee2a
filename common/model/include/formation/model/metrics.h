#pragma once
// The mission's figures, computed from what was flown (the trajectory) and
// the scenario only, so that any tool recomputing them from trajectory.csv
// gets the same numbers. One module for formation_reference and the
// ground station. Definitions: docs/model.md, "Metrics".

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formation/model/safety.h"
#include "formation/model/scenario.h"
#include "formation/model/scenario_timeline.h"
#include "formation/model/stage_cost.h"
#include "formation/model/trajectory_row.h"

namespace formation::model {

struct SolverStats {
  std::vector<double> solve_ms;  // one entry per solve
  int max_iter_hits = 0;
  int failures = 0;              // solves whose plan was not used
};

// Connectivity of the live UAVs at one step.
struct ConnectivitySample {
  double t = 0;
  int edges = 0;
  int components = 0;
  double lambda2 = 0;
  int link_breaks = 0;  // links present at the previous step and gone now
  std::vector<std::pair<int, int>> links;  // UAV ids
};

struct PerUav {
  double overall = 0;
  std::map<int, double> per_uav;
};

struct MissionResults {
  std::string scenario;
  std::string policy;
  std::string shield = "frozen";  // the scenario's model.shield: which joint problem was flown
  int steps = 0;
  double sim_time_s = 0;
  double wall_s = 0;
  PerUav p_r, p_m;
  double energy_j = 0;
  double effort = 0;
  // Σ_i ω_i Σ_t [w_t ‖p − p_ref‖² + ‖u‖²_M + w_e E]: tracking and effort only
  double tracking_effort = 0;
  // Everything the planner weighs, term by term, summed over the flown
  // UAV-steps (stage_cost.h): what runs are compared on.
  StageCost cost;
  double min_separation_m = 0;
  int collisions = 0;
  double terrain_clearance_min_m = 0;
  double connected_fraction = 0;
  int disconnected_steps = 0;           // steps whose live UAVs were not one component
  int terrain_incursions = 0;           // UAV-steps below the exact terrain
  int clearance_margin_shortfalls = 0;  // UAV-steps above it but within safety.terrain_clearance
  double lambda2_min = 0;
  int link_breaks = 0;
  double tracking_rms_m = 0;
  SolverStats solver;
  // Exchange rounds per planned UAV-step (TrajectoryRow::rounds > 0; none
  // in a joint run).
  struct RoundsPerStep {
    long long samples = 0;
    double mean = 0;
    int p99 = 0, max = 0;
  } rounds_per_step;
  SafetyVerdict safety;  // judged from the figures above (safety.h)

  nlohmann::json to_json() const;
};

// The scenario `s` as flown at one step: the rows' recorded slots, targets
// and membership applied. A UAV without a row (killed or lost) is out of the
// formation once any row names an epoch above 0 (a reconfiguration
// happened); before that, and in the --no-reconfigure ablation, it keeps its
// slot in the formation's centre.
Scenario as_flown(const Scenario& s, const std::vector<TrajectoryRow>& step);

// Rows grouped by time step, in time order (rows of one step share t).
std::vector<std::vector<TrajectoryRow>> group_by_step(const std::vector<TrajectoryRow>& rows);

std::vector<ConnectivitySample> connectivity_series(const Scenario& scenario,
                                                    const std::vector<TrajectoryRow>& rows);

MissionResults compute_results(const Scenario& scenario, const std::vector<TrajectoryRow>& rows,
                               const SolverStats& solver, double wall_s, const std::string& policy);
// Threats changed while flying: each step is judged against the version in force.
MissionResults compute_results(const ScenarioTimeline& timeline, const std::vector<TrajectoryRow>& rows,
                               const SolverStats& solver, double wall_s, const std::string& policy);

// Files are written to a temporary name and renamed, so a reader never sees
// half a file. Throws std::runtime_error naming the path on failure.
void write_trajectory_csv(const std::string& path, const std::vector<TrajectoryRow>& rows);
// trajectory.csv's header line and a row's line, as write_trajectory_csv
// writes them (each ends in a newline).
const char* trajectory_csv_header();
std::string trajectory_csv_line(const TrajectoryRow& row);
std::vector<TrajectoryRow> read_trajectory_csv(const std::string& path);
void write_connectivity_csv(const std::string& path, const std::vector<ConnectivitySample>& series);
void write_text_atomically(const std::string& path, const std::string& text);
// One CSV line's cells, with RFC 4180 quoting ("a,b" is one cell, "" a quote),
// and one field quoted that way.
std::vector<std::string> csv_cells(const std::string& line);
std::string csv_quoted(const std::string& text);

}  // namespace formation::model
