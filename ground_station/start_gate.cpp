#include "start_gate.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

#include "clocks.h"

namespace formation::ground_station {

namespace {
using Clock = std::chrono::steady_clock;

// The estimate of a clock is the smallest delay of an agent's hellos (100
// ms apart), so it only falls with more of them. An agent that matched
// last under load may have sent one or two, late: seen on 24 namespace
// hosts on one machine, a clock "73 ms behind" where all share one clock.
// A real offset stays; a delay does not: refused only if it stays above
// the limit for this long.
constexpr auto kClockSettle = std::chrono::seconds(3);
}  // namespace

StartVerdict wait_for_start(dds::Node& node, ReportCollector& collector, const std::function<int()>& readers_matched,
                            const StartGateOptions& o, Clock::time_point joined, const std::atomic<bool>& interrupted) {
  const auto give_up = joined + std::chrono::seconds(o.join_timeout_s);
  // Another mission on this domain, there before this one, is found
  // during discovery, before anything flies: refused (its samples would be
  // refused one by one, but two missions on one domain double every
  // reader's load). A younger one is left to yield in its own start gate,
  // so that of two launches on one domain one flies. A second of discovery
  // at least, so that a running mission has been seen.
  const auto other_mission = [&] { return !node.older_missions().empty(); };
  const auto unreachable = [&] {
    return dds::unreachable_discovery_servers(node, std::chrono::duration<double>(Clock::now() - joined).count());
  };
  const auto ready = [&](const ReportCollector::View& heard) {
    return other_mission() || unreachable() ||
           (heard.hellos() == o.agents && readers_matched() >= o.agents &&
            Clock::now() - joined >= std::chrono::seconds(1));
  };
  // (Discovery does not wake the collector: look again every 100 ms.)
  bool is_ready = false;
  while (!is_ready && !interrupted && Clock::now() < give_up)
    is_ready = collector.wait_until(std::min(give_up, Clock::now() + std::chrono::milliseconds(100)), ready);
  if (!is_ready) is_ready = collector.wait_until(Clock::now(), ready);  // as it stands at the end
  if (const auto why = unreachable()) return {1, *why};
  if (!is_ready) {
    const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
    return {interrupted ? 130 : 1,
            fmt::format("only {} of {} agents appeared within {} s (--join-timeout-s){}", collector.hellos(), o.agents,
                        o.join_timeout_s,
                        servers && *servers ? std::string(" (discovery through ROS_DISCOVERY_SERVER=") + servers +
                                                  ": is a server reachable?)"
                                            : std::string())};
  }
  if (other_mission())
    return {kExitDomainInUse, fmt::format("DDS domain {} is in use by another mission ({}); nothing was flown: "
                                          "choose another --domain",
                                          o.domain, node.older_missions().front())};
  if (o.realtime) {
    const auto settle = Clock::now() + kClockSettle;
    while (clock_refusal(collector.clock_samples(), o.max_clock_skew_ms) && Clock::now() < settle && !interrupted)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (const auto why = clock_refusal(collector.clock_samples(), o.max_clock_skew_ms)) return {1, *why};
  }
  return {};
}

}  // namespace formation::ground_station
