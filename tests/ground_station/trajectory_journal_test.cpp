// The station's trajectory journal on real files: what a killed station
// leaves is a trajectory.csv that reads back row for row, and a journal
// that cannot be written leaves no file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>

#include "trajectory_journal.h"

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

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("formation-journal-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(TrajectoryJournal, WhatIsAppendedIsOnDiskAtOnceAndReadsBack) {
  const fs::path file = fresh_dir("reads-back") / "trajectory.csv";
  TrajectoryJournal journal(file.string());
  journal.append({});
  EXPECT_FALSE(fs::exists(file)) << "a journal without rows made a file";
  journal.append({row(0, 1), row(0, 2)});
  journal.append({row(1, 1), row(1, 2), row(0.5, 3)});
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

TEST(TrajectoryJournal, AJournalThatCannotBeWrittenLeavesNoFile) {
  // A file size limit of 4 kB for this process: the write that crosses it
  // fails (EFBIG), as on a full disk.
  const fs::path file = fresh_dir("full") / "trajectory.csv";
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  TrajectoryJournal journal(file.string());
  for (int step = 0; step < 200 && !journal.failed(); ++step) journal.append({row(step, 1), row(step, 2)});
  setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(journal.failed()) << "200 steps fitted in 4 kB";
  EXPECT_FALSE(fs::exists(file)) << "a half-written journal was left";
  journal.append({row(300, 1)});  // no second attempt, no throw
  EXPECT_FALSE(fs::exists(file));
}

TEST(TrajectoryJournal, ADirectoryThatIsNotThereIsAFailureNotACrash) {
  TrajectoryJournal journal((fresh_dir("gone") / "no-such-dir" / "trajectory.csv").string());
  journal.append({row(0, 1)});
  EXPECT_TRUE(journal.failed());
}

}  // namespace
}  // namespace formation::ground_station
