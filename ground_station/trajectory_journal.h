#pragma once
// trajectory.csv while the mission flies. Every row the station logs is
// appended and flushed with its step, so a station that is killed (SIGKILL,
// a crash, a power cut of its host after the kernel wrote the pages) leaves
// every step it had logged on disk, in the order logged: rows of a late
// report after later steps. At the end the results writer replaces the file
// whole, in time order (metrics.h: write_trajectory_csv, atomically).

#include <fstream>
#include <string>
#include <vector>

#include "formation/model/metrics.h"

namespace formation::ground_station {

class TrajectoryJournal {
 public:
  explicit TrajectoryJournal(std::string path) : path_(std::move(path)) {}
  // The file is made with the first rows: a mission that logs nothing
  // (refused at the start) leaves none.
  void append(const std::vector<model::TrajectoryRow>& rows);
  // Whether it stopped (a write failed: said once, and the file removed, so
  // that no half-written trajectory is taken for a whole one; the rows are
  // still written at the end).
  bool failed() const { return failed_; }
  // Before the final file replaces it: an open journal would keep the old
  // file's blocks allocated until the process ends (on a full disk, the
  // room the other outputs need).
  void close() {
    out_.close();
    closed_ = true;
  }

 private:
  std::string path_;
  std::ofstream out_;
  bool failed_ = false;
  bool closed_ = false;  // never reopened: that would truncate the final file
};

}  // namespace formation::ground_station
