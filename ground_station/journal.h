#pragma once
// An output file while the mission flies (trajectory.csv, events.csv).
// Every line the station logs is appended and flushed with its step, so a
// station that is killed (SIGKILL, a crash, a power cut of its host after
// the kernel wrote the pages) leaves every step it had logged on disk, in
// the order logged: rows of a late report after later steps. At the end
// the results writer replaces the file whole, in time order, atomically.
// A station that takes a mission back (--resume) appends to what its
// predecessor left.

#include <fstream>
#include <string>
#include <vector>

namespace formation::ground_station {

class Journal {
 public:
  // `header`: the file's first line, with its newline.
  Journal(std::string path, std::string header) : path_(std::move(path)), header_(std::move(header)) {}
  // The file is made with the first lines: a mission that logs nothing
  // (refused at the start) leaves none. Each line ends in a newline.
  void append(const std::vector<std::string>& lines);
  // Appends to the file a killed station left, from its last whole line
  // (a line it was writing when it was killed is cut off first).
  void resume();
  // Whether it stopped (a write failed: said once, and the file removed, so
  // that no half-written file is taken for a whole one; the lines are still
  // written at the end).
  bool failed() const { return failed_; }
  // Before the final file replaces it: an open journal would keep the old
  // file's blocks allocated until the process ends (on a full disk, the
  // room the other outputs need).
  void close() {
    out_.close();
    closed_ = true;
  }

 private:
  void fail();

  std::string path_, header_;
  std::ofstream out_;
  bool failed_ = false;
  bool closed_ = false;  // never reopened: that would truncate the final file
};

}  // namespace formation::ground_station
