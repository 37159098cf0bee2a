#pragma once
// report.html: one self-contained page per run (no network access needed to
// open it: the chart library, the map code and the data are inside it).
// Every run writes it as its last file; formation_report OUTDIR writes it
// again from the logs. What it shows: docs/report.md.

#include <nlohmann/json.hpp>
#include <string>

#include "formation/report/run_record.h"

namespace formation::report {

// What the page draws, computed from the record (step_figures.h for the
// geometry): tracks, threat map versions, jammed sectors, per-step series,
// event markers, the solve-time histogram and the run's figures.
nlohmann::json report_data(const RunRecord& run);

// One threat as the map (web/map.js) draws it: mountains as their footprint
// polygon, radars and missile sites as a centre and ranges. Also the
// dashboard's.
nlohmann::json map_threat(const model::Threat& threat);
// 0 reconnaissance, 1 radar jammer, 2 missile jammer (map.js's colours).
int role_index(model::Role role);

// report_data as JSON into `path` (atomically): what recordings are made
// from (docs/recording.md). Throws ReportError.
void write_report_data(const std::string& out_dir, const std::string& path);

// The page around the data.
std::string report_html(const nlohmann::json& data);

// read_run + report_data + report_html into DIR/report.html (atomically);
// returns its path. Throws ReportError.
std::string write_report(const std::string& out_dir);

}  // namespace formation::report
