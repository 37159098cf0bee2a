// The station's journals on real files: what a killed station leaves is a
// trajectory.csv that reads back row for row, a resumed journal appends to
// it from its last whole line, and a journal that cannot be written leaves
// no file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <fstream>

#include "formation/model/metrics.h"
#include "journal.h"

namespace formation::ground_station {
namespace {

namespace fs = std::filesystem;

model::TrajectoryRow row(double t, int id) {
  model::TrajectoryRow r;
  r.t = t;
  r.id = id;
  r.p = {100.0 * id, -3.25 * t, 1500.0};
  r.v = 40;
  r.targets = {"radar,1", "missile-2"};  // a comma: quoted
  return r;
}

std::vector<std::string> lines(const std::vector<model::TrajectoryRow>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(model::trajectory_csv_line(r));
  return out;
}

Journal trajectory_journal(const fs::path& file) { return Journal(file.string(), model::trajectory_csv_header()); }

// This process's directory of test files, removed when its tests end.
const fs::path& work_dir() {
  static const fs::path dir = fs::temp_directory_path() / ("formation-journal-test-" + std::to_string(::getpid()));
  return dir;
}
class RemoveWorkDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(work_dir(), ignored);
  }
};
[[maybe_unused]] const auto* const kRemoveWorkDir = ::testing::AddGlobalTestEnvironment(new RemoveWorkDir);

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = work_dir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Journal, WhatIsAppendedIsOnDiskAtOnceAndReadsBack) {
  const fs::path file = fresh_dir("reads-back") / "trajectory.csv";
  Journal journal = trajectory_journal(file);
  journal.append({});
  EXPECT_FALSE(fs::exists(file)) << "a journal without rows made a file";
  journal.append(lines({row(0, 1), row(0, 2)}));
  journal.append(lines({row(1, 1), row(1, 2), row(0.5, 3)}));
  // Read while the journal is still open, as after a SIGKILL.
  const auto back = model::read_trajectory_csv(file.string());
  ASSERT_EQ(back.size(), 5u);
  EXPECT_EQ(back[4].id, 3);
  EXPECT_DOUBLE_EQ(back[4].t, 0.5);
  EXPECT_DOUBLE_EQ(back[2].p.y(), -3.25);
  EXPECT_EQ(back[1].targets, row(0, 2).targets);
  EXPECT_FALSE(journal.failed());
  // The final file has the same lines, in time order.
  const fs::path whole = file.parent_path() / "whole.csv";
  model::write_trajectory_csv(whole.string(), {row(0, 1), row(0, 2), row(0.5, 3), row(1, 1), row(1, 2)});
  EXPECT_EQ(model::read_trajectory_csv(whole.string()).size(), 5u);
}

TEST(Journal, AJournalThatCannotBeWrittenLeavesNoFile) {
  // A file size limit of 4 kB for this process: the write that crosses it
  // fails (EFBIG), as on a full disk.
  const fs::path file = fresh_dir("full") / "trajectory.csv";
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  Journal journal = trajectory_journal(file);
  for (int step = 0; step < 200 && !journal.failed(); ++step) journal.append(lines({row(step, 1), row(step, 2)}));
  setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(journal.failed()) << "200 steps fitted in 4 kB";
  EXPECT_FALSE(fs::exists(file)) << "a half-written journal was left";
  journal.append(lines({row(300, 1)}));  // no second attempt, no throw
  EXPECT_FALSE(fs::exists(file));
}

TEST(Journal, ADirectoryThatIsNotThereIsAFailureNotACrash) {
  Journal journal = trajectory_journal(fresh_dir("gone") / "no-such-dir" / "trajectory.csv");
  journal.append(lines({row(0, 1)}));
  EXPECT_TRUE(journal.failed());
}

// A station killed mid-line leaves half a row; the one that takes the
// mission back cuts it off and appends after the last whole row.
TEST(Journal, AResumedJournalCutsAHalfLineAndAppendsAfterTheRest) {
  const fs::path file = fresh_dir("resumed") / "trajectory.csv";
  {
    Journal first = trajectory_journal(file);
    first.append(lines({row(0, 1), row(0, 2)}));
  }
  {
    std::ofstream killed(file, std::ios::app);
    killed << "1,1,45.5,0";  // the start of a row, no newline
  }
  Journal second = trajectory_journal(file);
  second.resume();
  second.append(lines({row(1, 1), row(1, 2)}));
  EXPECT_FALSE(second.failed());
  const auto back = model::read_trajectory_csv(file.string());
  ASSERT_EQ(back.size(), 4u);
  EXPECT_DOUBLE_EQ(back[2].t, 1.0);
  EXPECT_EQ(back[2].id, 1);
  EXPECT_DOUBLE_EQ(back[2].p.x(), 100.0);
}

// Nothing to take back: the first append writes the header as for a new one.
TEST(Journal, AResumedJournalWithoutAFileStartsOne) {
  const fs::path file = fresh_dir("resumed-none") / "trajectory.csv";
  Journal journal = trajectory_journal(file);
  journal.resume();
  EXPECT_FALSE(fs::exists(file));
  journal.append(lines({row(0, 1)}));
  EXPECT_EQ(model::read_trajectory_csv(file.string()).size(), 1u);
}

}  // namespace
}  // namespace formation::ground_station
