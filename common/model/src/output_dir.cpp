#include "formation/model/output_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace formation::model {

const char* const kRunOutputs[11] = {"results.json", "trajectory.csv", "connectivity.csv", "events.csv",
                                     "links.csv",    "scenario.yaml",  "threats.json",     "solver.csv",
                                     "report.html",  "station.json",   "run.mcap"};

void check_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw std::runtime_error("the output directory is empty");
  std::error_code ec;
  fs::path at = fs::absolute(fs::path(dir), ec);
  if (ec) throw std::runtime_error(dir + ": " + ec.message());
  // The path itself, else its nearest parent that exists.
  while (!fs::exists(at, ec)) {
    if (!at.has_parent_path() || at.parent_path() == at) break;
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec))
    throw std::runtime_error(dir + ": cannot create the output directory: " + at.string() + " is not a directory");
  if (::access(at.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error(dir + ": the output directory is not writable (" + at.string() + ")");
}

void prepare_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path out(dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw std::runtime_error(dir + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));
  const fs::path probe = out / ".write-test";
  if (!std::ofstream(probe)) throw std::runtime_error(dir + ": the output directory is not writable");
  fs::remove(probe, ec);
  bool moved = false;
  for (const char* name : kRunOutputs) {
    if (!fs::exists(out / name)) continue;
    if (!moved) {
      fs::create_directories(out / "previous-run");
      for (const char* old : kRunOutputs) fs::remove(out / "previous-run" / old);
      moved = true;
    }
    fs::rename(out / name, out / "previous-run" / name);
  }
}

}  // namespace formation::model
