// The ground station's parts that need no DDS: the report collector (what
// a step's collection takes, late reports included), the clock check, and
// the sums of the agents' reports.
#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>

#include <atomic>
#include <fstream>

#include "clocks.h"
#include "comms_totals.h"
#include "report_collector.h"
#include "station_record.h"

namespace formation::ground_station {
namespace {

msg::UavState report(int id, int step, int round = -1) {
  msg::UavState m;
  m.id(id);
  m.step(step);
  m.round(round);
  return m;
}

TEST(ReportCollector, AStepTakesItsReportsAndTheLateOnesOfEarlierSteps) {
  std::atomic<bool> interrupted{false};
  ReportCollector c(interrupted);
  c.put(report(1, -1, 0));  // hello
  c.put(report(1, 4));
  c.put(report(2, 5));
  c.put(report(1, 5, 0));  // a round-0 state: not a report
  EXPECT_EQ(c.hellos(), 1);
  ReportCollector::Collected five = c.take(5);
  EXPECT_EQ(five.now.size(), 1u);
  EXPECT_EQ(five.now.count(2), 1u);
  ASSERT_EQ(five.late.count(4), 1u) << "step 4's report came after step 4 was collected";
  EXPECT_EQ(five.late.at(4).count(1), 1u);
  // UAV 1's report of step 5 comes late; step 6 takes it as late.
  c.put(report(1, 5));
  ReportCollector::Collected six = c.take(6);
  EXPECT_TRUE(six.now.empty());
  ASSERT_EQ(six.late.count(5), 1u);
  EXPECT_EQ(six.late.at(5).size(), 2u) << "both of step 5 (the caller skips the one it logged)";
  EXPECT_TRUE(c.take(7).late.empty()) << "older steps are forgotten";
}

TEST(ReportCollector, AWaitEndsWhenReadyAtTheDeadlineOrOnInterrupt) {
  std::atomic<bool> interrupted{false};
  ReportCollector c(interrupted);
  c.put(report(3, 0));
  const auto soon = ReportCollector::Clock::now() + std::chrono::milliseconds(20);
  EXPECT_TRUE(c.wait_until(soon, [](const ReportCollector::View& v) { return v.reported(0, 3); }));
  EXPECT_FALSE(c.wait_until(soon, [](const ReportCollector::View& v) { return v.reports(1) > 0; }));
  EXPECT_TRUE(c.heard(3).has_value());
  EXPECT_FALSE(c.heard(4).has_value());
  interrupted = true;
  EXPECT_FALSE(c.wait_until(ReportCollector::Clock::now() + std::chrono::seconds(5),
                            [](const ReportCollector::View&) { return true; }));
}

TEST(Clocks, AnAgentsClockBeyondTheLimitEitherWayIsRefusedByName) {
  ReportCollector::ClockSamples clocks;
  clocks.up_s = {{1, 0.004}, {2, -0.003}};
  EXPECT_FALSE(clock_refusal(clocks, 50));
  clocks.up_s[3] = -0.080;
  const auto why = clock_refusal(clocks, 50);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("UAV 3's clock is 80 ms ahead of the station's"), std::string::npos) << *why;
  clocks.down_s = {{1, 0.010}};
  const nlohmann::json f = clock_figures(clocks, 50);
  EXPECT_DOUBLE_EQ(f["per_uav"]["1"]["offset_ms"].get<double>(), 3.0);   // (10 − 4) / 2
  EXPECT_DOUBLE_EQ(f["per_uav"]["1"]["delay_ms"].get<double>(), 7.0);    // (10 + 4) / 2
  EXPECT_FALSE(f["per_uav"].contains("2")) << "no samples the other way";
}

TEST(CommsTotals, SumTheAgentsLastReports) {
  CommsTotals t;
  msg::UavState a = report(1, 9), b = report(2, 9);
  a.round_received(30);
  b.round_received(10);
  a.planning().state_misses(1);
  a.planning().stale(1);
  b.planning().link_fallbacks(3);
  a.planning().max_split_shortfall_m(0.5);
  b.planning().max_split_shortfall_m(1.5);
  a.planning().plan_s(2.0);
  b.planning().plan_s(4.0);
  a.dropped(1);
  t.add(a);
  t.add(b);
  const nlohmann::json comms = t.comms_json(10, 5, 0, 0);
  EXPECT_EQ(comms["round_samples_received"].get<unsigned long long>(), 40u);
  EXPECT_DOUBLE_EQ(comms["round_samples_received_per_step"].get<double>(), 4.0);
  EXPECT_EQ(comms["neighbour_misses"].get<unsigned long long>(), 2u);
  EXPECT_EQ(comms["messages_dropped"].get<unsigned long long>(), 6u) << "the agents' and the station's own";
  EXPECT_DOUBLE_EQ(comms["max_split_shortfall_m"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(t.step_time_json(10)["solving"].get<double>(), 1e3 * 6.0 / 2 / 10);
  // The planners' records, summed as the in-process swarm sums its own.
  const nlohmann::json planned = planning::to_json(t.planning);
  EXPECT_EQ(planned["link_fallbacks"].get<unsigned long long>(), 3u);
  EXPECT_EQ(planned["state_misses"].get<unsigned long long>(), 1u);
  EXPECT_DOUBLE_EQ(planned["max_split_shortfall_m"].get<double>(), 1.5);
}

// station.json: what a successor needs reads back, and what is not a
// record is refused with the file's name and the field.
TEST(StationRecord, ReadsBackAndRefusesWhatIsNotARecord) {
  // This process's own file (two suites may run at once), removed after.
  const std::string path = ::testing::TempDir() + "station-record-test-" + std::to_string(::getpid()) + ".json";
  struct Removed {
    std::string path;
    ~Removed() { std::remove(path.c_str()); }
  } removed{path};
  write_station_record(path, {0x5eedULL, 0xabcdef0123456789ULL, 1760000000123456789LL});
  const StationRecord back = read_station_record(path);
  EXPECT_EQ(back.mission, 0x5eedULL);
  EXPECT_EQ(back.scenario_hash, 0xabcdef0123456789ULL);
  EXPECT_EQ(back.epoch_ns, 1760000000123456789LL);
  const auto refusal = [&](const std::string& text) {
    std::ofstream(path, std::ios::trunc) << text;
    try {
      read_station_record(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("{").find("not JSON"), std::string::npos);
  EXPECT_NE(refusal(R"({"mission": "xyz", "scenario_hash": "1", "epoch_ns": 5})").find("mission"), std::string::npos);
  EXPECT_NE(refusal(R"({"mission": "1", "scenario_hash": "1", "epoch_ns": -5})").find("epoch_ns"), std::string::npos);
  EXPECT_NE(refusal(R"({"mission": "1", "epoch_ns": 5})").find("scenario_hash"), std::string::npos);
  EXPECT_NE(refusal("{}").find(path), std::string::npos);
  EXPECT_THROW(read_station_record(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace formation::ground_station
