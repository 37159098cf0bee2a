#pragma once
// What a run keeps beside its figures so that its report can be drawn again
// from the output directory alone (formation_report OUTDIR): the scenario
// file as it was read, the threat map in force over time (operator commands
// change it while flying), and the time of every solve. Written atomically;
// readers throw std::runtime_error naming the file and what is wrong.

#include <string>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/scenario_timeline.h"

namespace formation::model {

// A file's bytes (the scenario file, read when the run starts, so that a
// file edited while flying is not what the record keeps).
std::string read_text_file(const std::string& path);
// DIR/scenario.yaml: the bytes of the scenario file the run read.
void write_scenario_copy(const std::string& out_dir, const std::string& scenario_text);

// DIR/threats.json: {"versions": [{"from_t": t or null, "threats": [...]}]},
// one entry per version of the timeline, threats in the scenario schema's
// fields (disappear_at null for "never").
void write_threat_timeline(const std::string& path, const ScenarioTimeline& timeline);
// The timeline again: `initial` (the scenario file's version) with each
// version's threats; every threat passes limits::check_threat.
ScenarioTimeline read_threat_timeline(const std::string& path, const Scenario& initial);

// DIR/solver.csv: one line per solve, its wall time [ms] (per agent and
// round for the distributed runs, one joint solve per step for the reference).
void write_solver_csv(const std::string& path, const std::vector<double>& solve_ms);
std::vector<double> read_solver_csv(const std::string& path);

}  // namespace formation::model
