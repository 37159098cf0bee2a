#pragma once
// What the process-level tests share: a shell, the paper scenario cut to
// length, the launcher's command line, and readers of the output files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "formation/model/metrics.h"

namespace formation::test {
namespace fs = std::filesystem;

// Each test binary works in its own directory of its build tree, made
// before any test runs: a test run alone (ctest runs each in a process of
// its own, in any order) finds it, and two builds' suites running at once
// on one host never share it.
inline const fs::path kWork = [] {
  const fs::path dir = fs::path(FORMATION_BUILD_DIR) / "test-work" / FORMATION_TEST_WORK_NAME;
  fs::create_directories(dir);
  return dir;
}();

inline int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string paper_text() {
  std::ifstream in(FORMATION_PAPER_SCENARIO);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The paper scenario, `seconds` long, with `edit` applied to its text.
inline fs::path scenario(const std::string& name, int seconds, const std::function<std::string(std::string)>& edit = {}) {
  fs::create_directories(kWork);
  std::string text = std::regex_replace(paper_text(), std::regex("duration: 200"), "duration: " + std::to_string(seconds));
  if (edit) text = edit(text);
  const fs::path out = kWork / (name + ".yaml");
  std::ofstream(out) << text;
  return out;
}
inline fs::path short_scenario() { return scenario("paper-short", 40); }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};
inline Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  const auto split = [](const std::string& l) { return formation::model::csv_cells(l); };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(split(line));
  return csv;
}


inline nlohmann::json results(const fs::path& dir) {
  std::ifstream in(dir / "results.json");
  return nlohmann::json::parse(in);
}

inline std::string file_text(const fs::path& path) {  // empty when missing
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Whether `text` appears in the file at `log` within `seconds` (polled).
inline bool wait_for_text(const fs::path& log, const std::string& text, int seconds) {
  for (int i = 0; i < seconds * 10; ++i) {
    if (file_text(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

inline std::string run_local(const fs::path& scenario_file, const fs::path& out, const std::string& options = "") {
  fs::remove_all(out);
  return "FORMATION_BIN_DIR=" + std::string(FORMATION_BUILD_DIR) + " " + FORMATION_RUN_LOCAL + " " +
         scenario_file.string() + " " + out.string() + " " + options + " < /dev/null";
}

inline nlohmann::json run_distributed(const std::string& name, const fs::path& scenario_file = short_scenario(),
                               const std::string& options = "") {
  const fs::path out = kWork / name;
  const std::string cmd = run_local(scenario_file, out, options);
  EXPECT_EQ(shell(cmd), 0) << cmd;
  return results(out);
}

}  // namespace formation::test
