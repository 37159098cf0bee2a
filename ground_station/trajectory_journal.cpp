#include "trajectory_journal.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace formation::ground_station {

void TrajectoryJournal::append(const std::vector<model::TrajectoryRow>& rows) {
  if (failed_ || closed_ || rows.empty()) return;
  if (!out_.is_open()) {
    out_.open(path_, std::ios::out | std::ios::trunc);
    if (out_) out_ << model::trajectory_csv_header();
  }
  for (const auto& row : rows) out_ << model::trajectory_csv_line(row);
  out_.flush();
  if (out_) return;
  const int error = errno;
  failed_ = true;
  out_.close();
  // Only a file this journal made (never, say, a device at that path).
  std::error_code ignored;
  if (std::filesystem::is_regular_file(path_, ignored)) std::filesystem::remove(path_, ignored);
  spdlog::warn("cannot write {} as the mission flies ({}): it is written at the end only", path_,
               std::strerror(error));
}

}  // namespace formation::ground_station
