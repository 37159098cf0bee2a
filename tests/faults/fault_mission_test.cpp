// Faults on real processes (docs/faults.md): an agent paused with SIGSTOP
// (lockstep and real time), an agent SIGKILLed and restarted with --rejoin,
// and a UAV cut off the network on namespace hosts with nftables. Each run
// is checked from its own files: the trajectory shows who flew when, the
// event log says who was lost and who came back, and the safety figures
// hold. The figures a user cares about (how long detection took) are
// printed for docs/faults.md, never asserted (tests do not assert wall time).
#include <unistd.h>

#include <cstdio>

#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include "mission_harness.h"

namespace {
using namespace formation::test;
namespace fs = std::filesystem;

// The pid of the one process whose command line matches `pattern`
// (pgrep -f), or 0. Read through a pipe: the fault tests run side by side,
// and a file shared between them was once read while another wrote it.
int pid_of(const std::string& pattern) {
  FILE* pipe = ::popen(("pgrep -f '" + pattern + "'").c_str(), "r");
  if (!pipe) return 0;
  int pid = 0;
  if (std::fscanf(pipe, "%d", &pid) != 1) pid = 0;
  ::pclose(pipe);
  return pid;
}

// The pid of one agent of the mission flown from `file`, or 0.
int agent_pid(const fs::path& file, int id) {
  return pid_of("[u]av_agent --scenario " + file.string() + " --id " + std::to_string(id) + " ");
}

// Launches `command` in the background; returns the file its exit code goes to.
fs::path launch(const std::string& name, const std::string& command) {
  const fs::path rc = kWork / (name + ".rc");
  fs::remove(rc);
  EXPECT_EQ(shell("(" + command + "; echo $? > " + rc.string() + ") &"), 0);
  return rc;
}

int wait_rc(const fs::path& rc, int seconds) {
  for (int i = 0; i < seconds * 10 && !fs::exists(rc); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::ifstream in(rc);
  int code = -1;
  in >> code;
  return code;
}

// deploy/run-netns.sh on `file` with `options`, its output to `log`.
int run_netns(const fs::path& file, const fs::path& out, const std::string& options, const fs::path& log) {
  return shell("FORMATION_BIN_DIR=" + std::string(FORMATION_BUILD_DIR) + " " + FORMATION_RUN_NETNS + " " +
               file.string() + " " + out.string() + " " + options + " > " + log.string() + " 2>&1");
}

struct Outage {
  int lost_step = -1, back_step = -1, reconfigured_step = -1, epochs = 0;
};
Outage outage_of(const fs::path& dir, int id) {
  const Csv events = read_csv(dir / "events.csv");
  Outage o;
  for (const auto& row : events.rows) {
    const std::string command = row[events.column("command")];
    const int step = std::stoi(row[events.column("step")]);
    if (command == "lost " + std::to_string(id) && o.lost_step < 0) o.lost_step = step;
    if (command == "rejoin " + std::to_string(id)) o.back_step = step;
    if (row[events.column("source")] == "reconfiguration") {
      ++o.epochs;
      if (o.reconfigured_step < 0) o.reconfigured_step = step;
    }
  }
  return o;
}

// What every faulty run must show: the mission flown to its end, no
// separation below d_min, and a trajectory that agrees with the counts
// (rows for a UAV at every step it reported in time, plus the steps whose
// report came late, never twice).
void expect_complete_and_safe(const fs::path& dir, int steps, int uavs) {
  ASSERT_TRUE(fs::exists(dir / "results.json")) << dir;
  const auto r = results(dir);
  EXPECT_EQ(r["steps"].get<int>(), steps);
  EXPECT_EQ(r["collisions"].get<int>(), 0);
  EXPECT_GE(r["min_separation_m"].get<double>(), 40.0 - 0.5);
  const Csv t = read_csv(dir / "trajectory.csv");
  std::map<int, int> rows;
  for (const auto& row : t.rows) ++rows[std::stoi(row[t.column("id")])];
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& row : t.rows)
    EXPECT_TRUE(seen.insert({row[t.column("t")], row[t.column("id")]}).second) << "a row twice";
  const auto count = [&](const char* key, int id) {
    const auto& m = r["faults"][key];
    return m.contains(std::to_string(id)) ? m[std::to_string(id)].get<int>() : 0;
  };
  for (int id = 1; id <= uavs; ++id)
    EXPECT_EQ(rows[id], steps - count("outage_steps", id) + count("late_rows", id))
        << "UAV " << id << ": rows and outage steps disagree";
}

TEST(LockstepFaults, ASigstoppedAgentCostsItsPauseNotTheMission) {
  const fs::path file = scenario("stop-lockstep", 400);
  const fs::path out = kWork / "stop-lockstep", log = kWork / "stop-lockstep.log";
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path rc = launch("stop-lockstep", run_local(file, out) + " > " + log.string() + " 2>&1");
  ASSERT_TRUE(wait_for_text(log, "mission start", 60)) << file_text(log);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const int pid = agent_pid(file, 3);
  ASSERT_GT(pid, 0);
  kill(pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(5));
  kill(pid, SIGCONT);
  EXPECT_EQ(wait_rc(rc, 120), 0) << file_text(log);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_complete_and_safe(out, 400, 6);
  const Outage o = outage_of(out, 3);
  std::printf("[ figures ] lockstep SIGSTOP 5 s: wall %.1f s; lost at step %d, back at step %d, epochs %d\n", wall,
              o.lost_step, o.back_step, o.epochs);
  if (o.lost_step >= 0) {
    EXPECT_GT(o.back_step, o.lost_step) << "lost and never back";
  }
}

TEST(RealTimeFaults, ASigkilledAgentRestartedWithRejoinIsBackInFormation) {
  const fs::path file = scenario("rejoin-realtime", 30);
  const fs::path out = kWork / "rejoin", log = kWork / "rejoin.log", agent_log = kWork / "rejoin-agent.log";
  const int domain = 81 + static_cast<int>(getpid() % 10);
  const fs::path rc = launch("rejoin", run_local(file, out, "--realtime --mission 4e01 --domain " + std::to_string(domain)) + " > " +
                                           log.string() + " 2>&1");
  ASSERT_TRUE(wait_for_text(log, "mission start", 60)) << file_text(log);
  std::this_thread::sleep_for(std::chrono::seconds(8));
  const int pid = agent_pid(file, 4);
  ASSERT_GT(pid, 0);
  kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const std::string agent = std::string(FORMATION_BUILD_DIR) + "/agent/uav_agent --scenario " + file.string() +
                            " --id 4 --realtime --rejoin --mission 4e01 --domain " + std::to_string(domain);
  const fs::path agent_rc = launch("rejoin-agent", agent + " > " + agent_log.string() + " 2>&1");
  // The launcher reports the killed agent's 137, and says which it was: that is what happened to it.
  EXPECT_EQ(wait_rc(rc, 90), 137) << file_text(log);
  EXPECT_NE(file_text(log).find("run-local: uav 4 (pid " + std::to_string(pid) + ") was killed by signal 9 (exit 137)"),
            std::string::npos)
      << file_text(log);
  EXPECT_EQ(wait_rc(agent_rc, 30), 0) << file_text(agent_log);
  EXPECT_NE(file_text(agent_log).find("rejoining after step"), std::string::npos) << file_text(agent_log);
  expect_complete_and_safe(out, 30, 6);
  const auto r = results(out);
  EXPECT_TRUE(r["lost_uavs"].empty()) << "UAV 4 is back at the end: " << r["lost_uavs"].dump();
  EXPECT_GT(r["faults"]["outage_steps"]["4"].get<int>(), 0) << "the outage is counted";
  const Outage o = outage_of(out, 4);
  EXPECT_GE(o.lost_step, 0);
  EXPECT_GT(o.back_step, o.lost_step);
  EXPECT_EQ(o.epochs, 2) << "out of the formation and back in";
  std::printf("[ figures ] SIGKILL + --rejoin: lost at step %d, back at step %d (killed ~8.5 s in, restarted 2 s later)\n",
              o.lost_step, o.back_step);
}

// The ground station SIGKILLed at a random moment of a real-time mission:
// the launcher starts it again 3 s later with --resume, and it takes the
// mission back. trajectory.csv holds every UAV at every step, those flown
// while no station listened included: the agents send them again.
TEST(RealTimeFaults, AKilledGroundStationIsStartedAgainAndTakesTheMissionBack) {
  const fs::path file = scenario("station-resume", 30);
  const fs::path out = kWork / "station-resume", log = kWork / "station-resume.log";
  const fs::path rc = launch("station-resume", run_local(file, out, "--realtime") + " > " + log.string() + " 2>&1");
  ASSERT_TRUE(wait_for_text(log, "mission start", 60)) << file_text(log);
  std::mt19937 random(std::random_device{}());
  const int after_ms = 2000 + static_cast<int>(random() % 14000);  // 2 to 16 s into the 30 s mission
  std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
  const int pid = pid_of("[g]round_station --scenario " + file.string() + " --out " + out.string() + " ");
  ASSERT_GT(pid, 0);
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_rc(rc, 120), 0) << file_text(log);
  EXPECT_NE(file_text(log).find("ground station was killed by signal 9; starting it again in 3 s"), std::string::npos)
      << file_text(log);
  expect_complete_and_safe(out, 30, 6);
  const Csv t = read_csv(out / "trajectory.csv");
  EXPECT_EQ(t.rows.size(), 30u * 6u) << "a UAV-step missing";
  const auto r = results(out);
  ASSERT_TRUE(r.contains("resumed")) << r.dump(2);
  const auto& resumed = r["resumed"];
  EXPECT_EQ(resumed["rows_still_missing"].get<int>(), 0) << resumed.dump();
  EXPECT_GT(resumed["at_step"].get<int>(), 0);
  EXPECT_EQ(resumed["rows_before"].get<int>() + resumed["rows_recovered"].get<int>() +
                6 * (30 - resumed["at_step"].get<int>()),
            30 * 6)
      << resumed.dump();
  EXPECT_TRUE(r["lost_uavs"].empty()) << r["lost_uavs"].dump();
  bool said = false;
  const Csv events = read_csv(out / "events.csv");
  for (const auto& row : events.rows) said = said || row[events.column("command")] == "resume";
  EXPECT_TRUE(said) << "no resume in events.csv";
  std::printf("[ figures ] station SIGKILL %.1f s after the start, again 3 s later: taken back at step %d; rows "
              "on disk %d, sent again %d, asked %d times\n",
              after_ms / 1000.0, resumed["at_step"].get<int>(), resumed["rows_before"].get<int>(),
              resumed["rows_recovered"].get<int>(), resumed["replay_commands"].get<int>());
}

TEST(RealTimeFaults, ASigstoppedAgentCatchesUpAndIsTakenBack) {
  const fs::path file = scenario("stop-realtime", 30);
  const fs::path out = kWork / "stop-realtime", log = kWork / "stop-realtime.log";
  const fs::path rc = launch("stop-realtime", run_local(file, out, "--realtime") + " > " + log.string() + " 2>&1");
  ASSERT_TRUE(wait_for_text(log, "mission start", 60)) << file_text(log);
  std::this_thread::sleep_for(std::chrono::seconds(8));
  const int pid = agent_pid(file, 2);
  ASSERT_GT(pid, 0);
  kill(pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(5));
  kill(pid, SIGCONT);
  EXPECT_EQ(wait_rc(rc, 90), 0) << file_text(log);
  expect_complete_and_safe(out, 30, 6);
  // The agent said something of its pause (its log lines are tagged "[uav 2]").
  EXPECT_NE(file_text(log).find("[uav 2] [warning]"), std::string::npos) << file_text(log);
  const Outage o = outage_of(out, 2);
  EXPECT_GE(o.lost_step, 0);
  EXPECT_GT(o.back_step, o.lost_step);
  std::printf("[ figures ] realtime SIGSTOP 5 s: lost at step %d, back at step %d\n", o.lost_step, o.back_step);
}

// Every UAV on its own namespace host over UDP; UAV 4's host drops all its
// packets for 5 s mid-mission (nftables), then passes them again.
// The multi-machine rehearsal (docs/deployment.md): every process on its
// own namespace host, started by deploy/run-host.sh from one hosts file, in
// real time over UDP. With no fault, every round arrives within its
// deadline, so the plans are exactly those of the one-host lockstep run:
// the same trajectory, bit for bit, hence the same safety figures.
void expect_as_on_one_host(const std::string& name, const std::string& options) {
  const fs::path file = scenario(name, 20);
  const fs::path out = kWork / name, log = kWork / (name + ".log"), one_host = kWork / (name + "-one-host");
  ASSERT_EQ(shell(run_local(file, one_host) + " > " + (kWork / (name + "-one-host.log")).string() + " 2>&1"), 0);
  const int code = run_netns(file, out, options, log);
  ASSERT_EQ(code, 0) << file_text(log);
  expect_complete_and_safe(out, 20, 6);
  const auto r = results(out), one = results(one_host);
  EXPECT_EQ(r["comms"]["neighbour_misses"], 0) << "a round missed its deadline";
  EXPECT_EQ(r["comms"]["state_deadline_misses"], 0);
  for (const char* figure : {"min_separation_m", "terrain_clearance_min_m", "collisions", "connected_fraction"})
    EXPECT_EQ(r[figure], one[figure]) << figure;
  EXPECT_EQ(file_text(out / "trajectory.csv"), file_text(one_host / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out / "hosts"));
  // The nftables counters of every host: each put traffic on its link.
  const Csv wire = read_csv(out / "wire.csv");
  ASSERT_EQ(wire.rows.size(), 7u) << file_text(out / "wire.csv");
  double wire_out = 0;
  for (const auto& row : wire.rows) {
    EXPECT_GT(std::stod(row[2]), 0) << row[0] << " put nothing on the wire";
    wire_out += std::stod(row[2]);
  }
  std::printf("[ figures ] %s: min separation %.1f m (one host %.1f), terrain clearance %.1f m, %.0f bytes on the "
              "wire per step, %s\n",
              name.c_str(), r["min_separation_m"].get<double>(), one["min_separation_m"].get<double>(),
              r["terrain_clearance_min_m"].get<double>(), wire_out / 20, r["comms"].dump().c_str());
}

TEST(NetnsHosts, TheMissionFliesAcrossHostsThroughDiscoveryServersAsOnOneHost) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces (CI runs as root)";
  expect_as_on_one_host("netns-servers", "");
  const std::string host1 = file_text(kWork / "netns-servers" / "host-h1.log");
  EXPECT_NE(host1.find("discovery server 1 at 198.18.0.2:11811"), std::string::npos) << host1;
  EXPECT_NE(host1.find("discovery through 198.18.0.1:11811;198.18.0.2:11811"), std::string::npos) << host1;
}

TEST(NetnsHosts, TheMissionFliesAcrossHostsWithDdsSecurityAsOnOneHost) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces (CI runs as root)";
  expect_as_on_one_host("netns-secure", "--security");
  EXPECT_NE(file_text(kWork / "netns-secure" / "host-h0.log").find("DDS Security"), std::string::npos);
}

TEST(NetnsHosts, AUavCutOffTheNetworkIsFlownAroundAndTakenBack) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces and nftables (CI runs as root)";
  const fs::path file = scenario("netns-drop", 40);
  const fs::path out = kWork / "netns-drop", log = kWork / "netns-drop.log";
  const int code = run_netns(file, out, "--drop 4 12 5", log);
  EXPECT_EQ(code, 0) << file_text(log);
  // Its own namespaces only: other rehearsals may be flying beside it.
  const std::string text = file_text(log);
  const std::string announced = "run-netns: hosts ";
  const std::size_t at = text.find(announced);
  ASSERT_NE(at, std::string::npos) << text;
  const std::size_t from = at + announced.size();
  const std::string name = text.substr(from, text.find('-', from) - from);
  ASSERT_FALSE(name.empty()) << text;
  EXPECT_NE(shell("ip netns list | grep -q '^" + name + "-'"), 0) << "namespaces " << name << "-* left behind";
  EXPECT_NE(text.find("packets,bytes dropped"), std::string::npos) << text;
  expect_complete_and_safe(out, 40, 6);
  const auto r = results(out);
  const Outage o = outage_of(out, 4);
  ASSERT_GE(o.lost_step, 0) << "the silent UAV was never detected";
  EXPECT_GT(o.back_step, o.lost_step) << "it never came back";
  EXPECT_TRUE(r["lost_uavs"].empty());
  // Wall-clock fault times on the mission's step grid.
  const Csv faults = read_csv(out / "netfaults.csv");
  ASSERT_EQ(faults.rows.size(), 2u);
  const double start = r["start_unix_s"].get<double>();
  const double dropped = std::stod(faults.rows[0][2]) - start, restored = std::stod(faults.rows[1][2]) - start;
  std::printf("[ figures ] netns drop of UAV 4 at t = %.2f s for %.2f s: lost at step %d (detected %.2f s after the "
              "drop), reconfigured at step %d, back at step %d (%.2f s after the restore)\n",
              dropped, restored - dropped, o.lost_step, o.lost_step - dropped, o.reconfigured_step, o.back_step,
              o.back_step - restored);
}

// Only the link between UAV 2's and UAV 3's hosts dropped for 5 s: nobody
// is lost (both still reach everyone else and the station), the filter
// really dropped their packets, the pair stayed apart (each guards the
// other from its last state meanwhile) and they hear each other after.
TEST(NetnsHosts, ALinkCutBetweenTwoHostsIsFlownAroundAndUsedAgain) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces and nftables (CI runs as root)";
  const fs::path file = scenario("netns-link", 40);
  const fs::path out = kWork / "netns-link", log = kWork / "netns-link.log";
  const int code = run_netns(file, out, "--drop-link 2 3 12 5", log);
  EXPECT_EQ(code, 0) << file_text(log);
  expect_complete_and_safe(out, 40, 6);
  const auto r = results(out);
  EXPECT_TRUE(r["faults"]["ever_lost_uavs"].empty()) << "a cut link is not a lost UAV";
  const std::string text = file_text(log);
  const auto at = text.find("packets,bytes dropped: ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_GT(std::stoi(text.substr(at + 23)), 0) << "the filter dropped nothing";
  const Csv faults = read_csv(out / "netfaults.csv");
  ASSERT_EQ(faults.rows.size(), 2u);
  const double restored = std::stod(faults.rows[1][2]) - r["start_unix_s"].get<double>();
  const Csv links = read_csv(out / "links.csv");
  int after = 0;
  for (const auto& row : links.rows)
    after += std::stod(row[0]) > restored + 2 && std::stoi(row[1]) == 2 && std::stoi(row[2]) == 3;
  EXPECT_GT(after, 0) << "2 did not hear 3 again";
}

// The ground station's host cut off for 8 s: every UAV flies on (real
// time does not need the station), says the station was lost and back, and
// the station logs the steps it missed from the reports that come late.
TEST(NetnsHosts, AGroundStationCutOffTheNetworkIsFlownWithoutAndResynchronises) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces and nftables (CI runs as root)";
  const fs::path file = scenario("netns-station", 40);
  const fs::path out = kWork / "netns-station", log = kWork / "netns-station.log";
  const int code = run_netns(file, out, "--drop station 10 8", log);
  EXPECT_EQ(code, 0) << file_text(log);
  expect_complete_and_safe(out, 40, 6);
  for (int id = 1; id <= 6; ++id) {
    const std::string agent = file_text(out / ("uav" + std::to_string(id) + ".log"));
    EXPECT_NE(agent.find("ground station lost; flying on"), std::string::npos) << "UAV " << id << ":\n" << agent;
    EXPECT_NE(agent.find("ground station back"), std::string::npos) << "UAV " << id << ":\n" << agent;
  }
  const auto r = results(out);
  EXPECT_TRUE(r["lost_uavs"].empty()) << r["lost_uavs"].dump();
  int late = 0;
  for (const auto& [id, n] : r["faults"]["late_rows"].items()) late += n.get<int>();
  std::printf("[ figures ] netns drop of the ground station for 8 s: %d late rows logged, epoch %d at the end\n", late,
              r["faults"]["assignment_epoch"].get<int>());
}

// Clocks (docs/deployment.md): UAV 3's clock made to read ahead with the
// agent's fault-injection option. 200 ms is beyond the station's 50 ms
// limit: refused before anything flies (exit 1, the UAV named). 20 ms is
// within it: the mission flies, and the offset the station derives from
// both directions is within a few milliseconds of 20 for UAV 3 and of 0
// for the others.
TEST(RealTimeFaults, AClockOffTheStationsIsMeasuredAndRefusedAboveTheLimit) {
  const fs::path file = scenario("clock-skew", 5);
  const std::string bin = FORMATION_BUILD_DIR;
  const auto fly = [&](int offset_ms, const fs::path& out) {
    fs::remove_all(out);
    fs::create_directories(out);
    // (Run from a script file: the shell of shell() would expand $gs.)
    const int domain = 95 + static_cast<int>((getpid() + offset_ms) % 6);
    const std::string common = " --scenario " + file.string() + " --realtime --domain " + std::to_string(domain);
    std::string script = bin + "/ground_station/ground_station" + common + " --out " + out.string() +
                         " --commands '' > " + (out / "gs.log").string() + " 2>&1 & gs=$!; ";
    for (int id = 1; id <= 6; ++id)
      script += bin + "/agent/uav_agent" + common + " --id " + std::to_string(id) +
                (id == 3 ? " --clock-offset-ms " + std::to_string(offset_ms) : std::string()) + " > " +
                (out / ("uav" + std::to_string(id) + ".log")).string() + " 2>&1 & ";
    script += "wait $gs; rc=$?; wait; exit $rc\n";
    std::ofstream(out / "fly.sh") << script;
    return shell("bash " + (out / "fly.sh").string());
  };
  const fs::path refused = kWork / "clock-refused";
  EXPECT_EQ(fly(200, refused), 1);
  const std::string log = file_text(refused / "gs.log");
  EXPECT_NE(log.find("UAV 3's clock is 200 ms ahead of the station's"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(refused / "results.json"));

  const fs::path flown = kWork / "clock-flown";
  ASSERT_EQ(fly(20, flown), 0) << file_text(flown / "gs.log");
  const auto clocks = results(flown)["clocks"];
  EXPECT_EQ(clocks["limit_ms"], 50.0);
  for (int id = 1; id <= 6; ++id) {
    const double offset = clocks["per_uav"][std::to_string(id)]["offset_ms"].get<double>();
    EXPECT_NEAR(offset, id == 3 ? 20.0 : 0.0, 5.0) << "UAV " << id;
  }
  std::printf("[ figures ] clock offsets measured (UAV 3 set 20 ms ahead): %s\n", clocks.dump().c_str());
}

// The multi-machine launcher's hosts file: every mistake refused with the
// line, exit 2, before anything starts.
TEST(HostsFile, BadHostsFilesAreRefusedBeforeAnythingStarts) {
  const fs::path file = scenario("hosts-file", 10), out = kWork / "hosts-out", log = kWork / "hosts.log";
  const std::string launcher = std::string("FORMATION_BIN_DIR=") + FORMATION_BUILD_DIR + " " + FORMATION_RUN_HOST;
  const auto run = [&](const std::string& hosts, const std::string& host = "a", const std::string& options = "--insecure") {
    const fs::path path = kWork / "hosts.txt";
    std::ofstream(path) << hosts;
    fs::remove_all(out);
    return shell(launcher + " " + path.string() + " " + host + " " + file.string() + " " + out.string() + " " + options +
                 " > " + log.string() + " 2>&1 < /dev/null");
  };
  const std::string good = "a 198.18.0.1 station discovery\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n";
  const struct {
    std::string hosts, host, options, says;
  } cases[] = {
      {"a 198.18.0.1 station discovery\nb 198.18.0.2 uav:1,2,3,7\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "hosts.txt:2: uav:7: "},
      {"a 198.18.0.1 station discovery uav:3\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "hosts.txt:2: UAV 3 is also on line 1"},
      {"a 198.18.0.1 station discovery\nb 198.18.0.2 uav:1,2,3\n", "a", "--insecure", "UAVs"},
      {"a 198.18.0.1 station discovery\nb 198.18.0.2 station uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "hosts.txt:2: a second station"},
      {"a 198.18.0.300 station discovery\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "not an IPv4 address"},
      {"a 198.18.0.1 station discovery:99\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "a port in [1024, 65535]"},
      {"a 198.18.0.1 station radar\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure",
       "'radar' is not station"},
      {"a 198.18.0.1 station\nb 198.18.0.2 uav:1,2,3\nc 198.18.0.3 uav:4,5,6\n", "a", "--insecure", "no discovery server"},
      {good, "z", "--insecure", "no host named z"},
      {good, "a", "", "say --security DIR"},
      {good, "a", "--security " + (kWork / "no-keystore").string(), "no keystore directory"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(run(c.hosts, c.host, c.options), 2) << c.says;
    EXPECT_NE(file_text(log).find(c.says), std::string::npos) << c.says << "\n" << file_text(log);
    EXPECT_FALSE(fs::exists(out / "ground_station.log")) << "something started: " << c.says;
  }
}

}  // namespace
