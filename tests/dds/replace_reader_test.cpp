// Node::replace_reader on the real transport: two participants of one
// mission in this process, the ground station's latched threat writer and
// an agent's threat reader.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>

#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"
#include "eventually.h"

namespace {

namespace dds = formation::dds;
namespace msg = formation::msg;
using namespace std::chrono_literals;

msg::Threat threat(int order, int revision) {
  msg::Threat t;
  t.id("radar-" + std::to_string(order));
  t.kind("radar");
  t.order(order);
  t.revision(revision);
  t.map_size(3);
  return t;
}

// A new reader in place of the old gets the writer's latched samples
// afresh, and the old reader's callback is called no more.
TEST(ReplaceReader, TheNewReaderGetsTheLatchedSamplesAndTheOldOneNothing) {
  // Above every other test's domains (a participant of another mission
  // would make a launcher on its domain yield).
  const int domain = 93 + static_cast<int>(::getpid() % 2);
  const dds::MissionId mission = dds::mission_of_text("replace-reader-test " + std::to_string(::getpid()));
  dds::Node station("ground_station", dds::default_qos_file(), domain, mission);
  dds::Node agent("uav1", dds::default_qos_file(), domain, mission);
  auto writer = station.writer(dds::threat_topic());
  for (int order = 0; order < 3; ++order) writer->write(threat(order, 1));

  std::atomic<int> old_heard{0}, new_heard{0};
  auto* first = agent.reader(dds::threat_topic(), [&](const msg::Threat&) { ++old_heard; });
  ASSERT_TRUE(eventually([&] { return old_heard == 3; })) << old_heard << " of 3 latched samples";

  auto* second = agent.replace_reader(first, dds::threat_topic(), [&](const msg::Threat&) { ++new_heard; });
  ASSERT_NE(second, first);
  ASSERT_TRUE(eventually([&] { return new_heard == 3; })) << new_heard << " of 3 latched samples";
  writer->write(threat(0, 2));
  ASSERT_TRUE(eventually([&] { return new_heard == 4; }));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(old_heard, 3) << "the replaced reader still took samples";
}

}  // namespace
