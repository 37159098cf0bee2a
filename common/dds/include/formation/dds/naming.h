#pragma once
// Names on the wire (docs/ros2.md). The formation's own: topic "uav/state"
// of type "formation::msg::UavState", as idl/formation.idl declares them.
// ROS 2's: topic "rt/uav/state" of type
// "formation_msgs::msg::dds_::UavState_", the names rmw_fastrtps gives the
// topic /uav/state of formation_msgs/msg/UavState, so `ros2 topic echo`,
// rosbag2 and Foxglove's ROS 2 source see the mission's topics. The samples
// are the same CDR either way (ros2/formation_msgs/msg/ is the IDL as .msg).

#include <string>

namespace formation::dds {

enum class Naming { kFormation, kRos2 };

// The package of the .msg definitions (ros2/formation_msgs).
inline constexpr const char* kRos2Package = "formation_msgs";

// A topic's name on the wire: `topic` ("uav/state") itself, or "rt/" + it.
std::string wire_topic_name(const std::string& topic, Naming naming);

// A type's name on the wire, from the IDL's ("formation::msg::UavState"):
// itself, or "formation_msgs::msg::dds_::UavState_". An IDL name that is not
// in module formation::msg has no ROS 2 name: std::invalid_argument.
std::string wire_type_name(const std::string& idl_type_name, Naming naming);

// "formation" or "ros2", for the log.
const char* to_text(Naming naming);

}  // namespace formation::dds
