#pragma once
// Whether this host can discover peers on a DDS domain. Participants on a
// domain find each other through one well-known UDP port, the domain's
// discovery multicast port (RTPS: 7400 + 250 × domain), which every
// participant binds shared (SO_REUSEADDR). A socket of another program that
// holds that port unshared (any UDP socket the kernel gave an ephemeral port
// can land on it: domains from 102 on lie in Linux's default ephemeral range,
// 32768–60999) lets no participant on this host bind it, and nobody
// discovers anybody: the mission would wait for its join timeout and fail.
#include <optional>
#include <string>

namespace formation::dds {

// The discovery multicast port of `domain` (0..232).
int discovery_multicast_port(int domain);

// Why `domain` cannot be used on this host (its discovery port is held by a
// socket that does not share it), or nullopt. With ROS_DISCOVERY_SERVER set
// the participants discover through the servers, not this port: nullopt.
std::optional<std::string> discovery_port_held(int domain);

}  // namespace formation::dds
