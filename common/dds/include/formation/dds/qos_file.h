#pragma once
// Where a program finds its QoS profiles when no --qos is given, in order:
//  1. FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS's own convention), when it
//     defines this project's profiles (check_qos_profiles); one set for
//     another project (a ROS 2 machine's) is passed over with a warning;
//  2. share/uav_formation/dds/formation_qos.xml beside the program's bin/
//     directory: <prefix>/bin/../share after `cmake --install`, and the
//     build tree's copy (build/share/...) for a program in build/<dir>/.
// No path of the source tree is compiled in: an installed program runs
// with the source checkout gone.

#include <stdexcept>
#include <string>

namespace formation::dds {

// The file to load, or a std::runtime_error naming what was looked for.
std::string default_qos_file();

// Throws std::runtime_error naming `path` and the first profile a program
// of this project needs that it does not define (formation_participant,
// stream_writer/_reader, latched_writer/_reader). A
// FASTRTPS_DEFAULT_PROFILES_FILE set for another project is the usual cause.
// (Whether the XML itself loads, Fast DDS says when the node is made.)
void check_qos_profiles(const std::string& path);

}  // namespace formation::dds
