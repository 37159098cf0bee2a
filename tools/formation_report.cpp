// formation_report OUTDIR: writes OUTDIR/report.html again from the run's
// logs alone (scenario.yaml, threats.json, trajectory.csv, connectivity.csv,
// events.csv, results.json, solver.csv), so that an old run can be looked at
// with today's pictures. --data FILE writes what the page draws, as JSON, to
// FILE instead (the recordings are made from it: docs/recording.md). Exit codes: 0 written, 2 a file missing or malformed
// (named; nothing is written), 1 failure.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "formation/log/log.h"
#include "formation/report/report.h"

int main(int argc, char** argv) {
  CLI::App app{"Mission report: OUTDIR/report.html from a run's output directory"};
  std::string out_dir;
  app.add_option("OUTDIR", out_dir, "a run's output directory (formation_reference --out, ground_station --out)")
      ->required();
  std::string data_file;
  app.add_option("--data", data_file,
                 "write what the page draws (tracks, threat map versions, jammed sectors, backbone, events) as "
                 "JSON to this file instead of report.html");
  std::string log_level = "info";
  formation::log::add_log_level_option(app, log_level);
  formation::log::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::log::init("formation_report", log_level);
  try {
    if (!data_file.empty()) {
      formation::report::write_report_data(out_dir, data_file);
      std::printf("report data: %s\n", data_file.c_str());
    } else {
      std::printf("report: %s\n", formation::report::write_report(out_dir).c_str());
    }
    return 0;
  } catch (const formation::report::ReportError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
