// Names on the wire (dds/naming.h): the formation's own pass through, and
// ROS 2's are the ones rmw_fastrtps and rmw_cyclonedds give a topic and a
// type of package formation_msgs.
#include <gtest/gtest.h>

#include <stdexcept>

#include "formation/dds/naming.h"
#include "formation/dds/writer_owners.h"
#include "formationPubSubTypes.h"

namespace {

namespace dds = formation::dds;
namespace msg = formation::msg;

TEST(WireNames, TheFormationsOwnAreTheIdlsNames) {
  EXPECT_EQ(dds::wire_topic_name("uav1/state", dds::Naming::kFormation), "uav1/state");
  EXPECT_EQ(dds::wire_type_name("formation::msg::UavState", dds::Naming::kFormation), "formation::msg::UavState");
}

TEST(WireNames, Ros2NamesAreRmwsNamesOfPackageFormationMsgs) {
  EXPECT_EQ(dds::wire_topic_name("uav3/round/uav1", dds::Naming::kRos2), "rt/uav3/round/uav1");
  EXPECT_EQ(dds::wire_topic_name("formation/threats", dds::Naming::kRos2), "rt/formation/threats");
  EXPECT_EQ(dds::wire_type_name(msg::UavStatePubSubType().getName(), dds::Naming::kRos2),
            "formation_msgs::msg::dds_::UavState_");
  EXPECT_EQ(dds::wire_type_name(msg::ConnectivityReportPubSubType().getName(), dds::Naming::kRos2),
            "formation_msgs::msg::dds_::ConnectivityReport_");
}

TEST(WireNames, ATypeOutsideTheIdlsModuleHasNoRos2Name) {
  EXPECT_THROW(dds::wire_type_name("other::msg::UavState", dds::Naming::kRos2), std::invalid_argument);
  EXPECT_THROW(dds::wire_type_name("formation::msg::", dds::Naming::kRos2), std::invalid_argument);
  EXPECT_THROW(dds::wire_type_name("formation::msg::inner::Type", dds::Naming::kRos2), std::invalid_argument);
}

// A stream writer's owner marker (its partition or user data, "Who wrote
// it"): one marker per UAV, and nothing else reads as one.
TEST(WireNames, AnOwnerMarkerNamesOneUavAndNothingElseIsOne) {
  for (int id : {0, 1, 7, 42, 999, 1000000}) EXPECT_EQ(dds::owner_from_marker(dds::owner_marker(id)), id) << id;
  for (const char* text : {"", "uav", "uav03", "uav-3", "uav3x", "xuav3", "UAV3", "uav 3", "uav10000000", "uav*"})
    EXPECT_EQ(dds::owner_from_marker(text), -1) << "'" << text << "'";
}

}  // namespace
