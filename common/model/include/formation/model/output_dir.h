#pragma once
// A run's output directory, made ready before anything is flown: created,
// proven writable, and cleared of a previous run's outputs, which are moved
// to DIR/previous-run/ (replacing an older copy there), so that a run that
// fails never leaves an earlier run's results.json looking like its own.

#include <string>

namespace formation::model {

// The files a run writes into its directory (metrics.h, mission/fault_state.h,
// flight_record.h, report/report.h), and the recording made from them
// (deploy/export-mcap.sh).
extern const char* const kRunOutputs[11];

// Throws std::runtime_error naming the directory and the reason.
void prepare_output_dir(const std::string& dir);

// Whether `dir` could be made the output directory, changing nothing (a
// --check): an existing directory that is writable, or a path whose nearest
// existing parent is a writable directory. Throws as prepare_output_dir.
void check_output_dir(const std::string& dir);

}  // namespace formation::model
