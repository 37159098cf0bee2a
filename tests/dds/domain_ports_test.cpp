// A domain whose discovery port another program holds is refused with the
// reason; one whose port is free, or shared as participants share it, is not.
#include "formation/dds/domain_ports.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>

namespace formation::dds {
namespace {

// A UDP socket bound to `port` on every address, shared or not.
struct HeldPort {
  int fd = -1;
  HeldPort(int port, bool shared) {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    const int on = 1;
    if (shared) ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ~HeldPort() {
    if (fd >= 0) ::close(fd);
  }
};

// A domain whose port nobody here holds (the test's own pid picks among
// 40, so two runs at once rarely try the same).
int quiet_domain() {
  for (int i = 0; i < 40; ++i) {
    const int domain = 190 + (static_cast<int>(::getpid()) + i) % 40;
    HeldPort probe(discovery_multicast_port(domain), false);
    if (probe.fd >= 0) return domain;
  }
  return -1;
}

TEST(DomainPorts, TheDiscoveryPortIsTheRtpsOne) {
  EXPECT_EQ(discovery_multicast_port(0), 7400);
  EXPECT_EQ(discovery_multicast_port(121), 37650);
  EXPECT_EQ(discovery_multicast_port(232), 65400);
}

TEST(DomainPorts, APortHeldUnsharedRefusesTheDomainAndSaysWhy) {
  ::unsetenv("ROS_DISCOVERY_SERVER");
  const int domain = quiet_domain();
  ASSERT_GE(domain, 0) << "every probed port is in use on this host";
  EXPECT_EQ(discovery_port_held(domain), std::nullopt);
  {
    HeldPort shared(discovery_multicast_port(domain), true);  // as a participant holds it
    ASSERT_GE(shared.fd, 0);
    EXPECT_EQ(discovery_port_held(domain), std::nullopt);
  }
  HeldPort other(discovery_multicast_port(domain), false);
  ASSERT_GE(other.fd, 0);
  const auto why = discovery_port_held(domain);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("DDS domain " + std::to_string(domain) + " cannot be used on this host"), std::string::npos) << *why;
  EXPECT_NE(why->find("UDP " + std::to_string(discovery_multicast_port(domain))), std::string::npos) << *why;
  EXPECT_NE(why->find("choose another --domain"), std::string::npos) << *why;
  // Discovery through servers does not use the port.
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
  EXPECT_EQ(discovery_port_held(domain), std::nullopt);
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

}  // namespace
}  // namespace formation::dds
