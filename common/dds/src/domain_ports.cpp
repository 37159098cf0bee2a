#include "formation/dds/domain_ports.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace formation::dds {

int discovery_multicast_port(int domain) { return 7400 + 250 * domain; }

std::optional<std::string> discovery_port_held(int domain) {
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  if (servers && *servers) return std::nullopt;
  const int port = discovery_multicast_port(domain);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return std::nullopt;  // no socket at all: the participant will say why
  // Bound as a participant binds it: shared, on every address.
  const int on = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool held = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 && errno == EADDRINUSE;
  ::close(fd);
  if (!held) return std::nullopt;
  return "DDS domain " + std::to_string(domain) + " cannot be used on this host: its discovery port, UDP " +
         std::to_string(port) + ", is held by a socket of another program that does not share it, so no " +
         "participant here could discover any other; nothing was flown: choose another --domain (one below 102 " +
         "keeps its ports out of Linux's default ephemeral range)";
}

}  // namespace formation::dds
