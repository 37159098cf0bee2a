// Reader::lapsed_after: when a writer's liveliness lapse means it went
// silent, on the real transport and for callbacks out of order.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"

namespace {

namespace dds = formation::dds;
namespace msg = formation::msg;
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

fdds::LivelinessChangedStatus alive(int count) {
  fdds::LivelinessChangedStatus s;
  s.alive_count = count;
  return s;
}

dds::Reader<msg::Threat> listener() {
  static std::atomic<unsigned long long> foreign{0}, bytes{0};
  return dds::Reader<msg::Threat>([](const msg::Threat&) {}, dds::MissionId{}, &foreign,
                                  [](msg::Threat&) { return 0u; }, &bytes);
}

TEST(ReaderLiveliness, AWriterNeverSeenAliveHasNotLapsed) {
  auto r = listener();
  EXPECT_FALSE(r.lapsed_after(std::nullopt));
  r.on_liveliness_changed(nullptr, alive(0));
  EXPECT_FALSE(r.lapsed_after(std::nullopt));
}

TEST(ReaderLiveliness, ALapseAfterTheLastSampleIsSilence) {
  auto r = listener();
  r.on_liveliness_changed(nullptr, alive(1));
  const auto sample = SteadyClock::now();
  EXPECT_FALSE(r.lapsed_after(sample)) << "alive";
  std::this_thread::sleep_for(1ms);
  r.on_liveliness_changed(nullptr, alive(0));
  EXPECT_TRUE(r.lapsed_after(sample));
  EXPECT_TRUE(r.lapsed_after(std::nullopt));
}

// A replaced participant's lapse delivered after its successor's match
// leaves the count at 0 while the successor writes: its samples after the
// lapse say it is alive.
TEST(ReaderLiveliness, ASampleAfterTheLapseOutweighsACountOfZero) {
  auto r = listener();
  r.on_liveliness_changed(nullptr, alive(1));
  r.on_liveliness_changed(nullptr, alive(2));
  r.on_liveliness_changed(nullptr, alive(0));  // out of order: the old one's lapse, last
  std::this_thread::sleep_for(1ms);
  EXPECT_FALSE(r.lapsed_after(SteadyClock::now()));
  r.on_liveliness_changed(nullptr, alive(1));
  EXPECT_FALSE(r.lapsed_after(std::nullopt)) << "alive again";
}

// On the real transport: a writer's participant deleted lapses its
// liveliness at the reader after the last sample it took.
TEST(ReaderLiveliness, ADeletedWritersParticipantLapsesAfterItsLastSample) {
  const int domain = 91 + static_cast<int>(::getpid() % 2);  // beside ReplaceReader's
  const dds::MissionId mission = dds::mission_of_text("reader-liveliness-test " + std::to_string(::getpid()));
  dds::Node station("ground_station", dds::default_qos_file(), domain, mission);
  auto agent = std::make_unique<dds::Node>("uav1", dds::default_qos_file(), domain, mission);
  std::atomic<SteadyClock::rep> last{0};
  auto* reader = station.reader(dds::threat_topic(), [&](const msg::Threat&) {
    last = SteadyClock::now().time_since_epoch().count();
  });
  auto writer = agent->writer(dds::threat_topic());
  msg::Threat t;
  t.id("radar-0");
  t.kind("radar");
  t.map_size(1);
  const auto until = [](auto pred) {
    const auto end = SteadyClock::now() + 20s;
    while (!pred() && SteadyClock::now() < end) std::this_thread::sleep_for(10ms);
    return pred();
  };
  ASSERT_TRUE(until([&] {
    writer->write(t);
    return last.load() != 0 && reader->alive_writers() > 0;
  }));
  const auto taken = [&] { return SteadyClock::time_point(SteadyClock::duration(last.load())); };
  EXPECT_FALSE(reader->lapsed_after(taken()));
  writer.reset();
  agent.reset();
  EXPECT_TRUE(until([&] { return reader->lapsed_after(taken()); })) << "alive writers " << reader->alive_writers();
}

// Another mission's writer on the same topic (a second launch on the
// domain, which yields and leaves) is not this mission's: matched and gone
// before this mission's writer came, it leaves nothing that lapses, and
// this mission's writer is counted when it comes.
TEST(ReaderLiveliness, AnotherMissionsWriterComingAndGoingIsNoLapse) {
  const int domain = 91 + static_cast<int>(::getpid() % 2);
  const dds::MissionId ours = dds::mission_of_text("reader-liveliness-ours " + std::to_string(::getpid()));
  const dds::MissionId theirs = dds::mission_of_text("reader-liveliness-theirs " + std::to_string(::getpid()));
  dds::Node agent("uav1", dds::default_qos_file(), domain, ours);
  auto* reader = agent.reader(dds::command_topic(), [](const msg::Command&) {});
  const auto until = [](auto pred, std::chrono::seconds patience = 20s) {
    const auto end = SteadyClock::now() + patience;
    while (!pred() && SteadyClock::now() < end) std::this_thread::sleep_for(10ms);
    return pred();
  };
  {
    dds::Node other("ground_station", dds::default_qos_file(), domain, theirs);
    auto writer = other.writer(dds::command_topic());
    ASSERT_TRUE(until([&] { return reader->matched() > 0; }));
    std::this_thread::sleep_for(500ms);  // its liveliness asserted
    EXPECT_EQ(reader->alive_writers(), 0) << "another mission's writer counted";
  }
  ASSERT_TRUE(until([&] { return reader->matched() == 0; }));
  std::this_thread::sleep_for(1500ms);  // past its 1 s lease
  EXPECT_FALSE(reader->ever_alive());
  EXPECT_FALSE(reader->lapsed_after(std::nullopt)) << "another mission's writer gone read as this mission's lost";
  dds::Node station("ground_station", dds::default_qos_file(), domain, ours);
  auto writer = station.writer(dds::command_topic());
  msg::Command c;
  c.kind("step");
  EXPECT_TRUE(until([&] {
    writer->write(c);
    return reader->alive_writers() == 1;
  })) << "this mission's writer not counted";
}

}  // namespace
