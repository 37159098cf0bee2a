#pragma once
// The mission's start, decided by the ground station: every agent heard
// (its hello) and every agent's command and threat readers matched on the
// station's side too (each agent checks its own side before its hello), so
// the step-0 command reaches everyone at once; never on a domain another
// mission uses, never without the discovery servers the environment names,
// and, in real time, never with an agent's clock off the station's.

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "formation/dds/node.h"
#include "report_collector.h"

namespace formation::ground_station {

struct StartGateOptions {
  int agents = 0;
  int join_timeout_s = 60;
  bool realtime = false;
  double max_clock_skew_ms = 50;
  int domain = 0;
};

// Why the mission may not start: nothing flies, and the station exits with
// the code (0: start; 4: the domain is another mission's).
struct StartVerdict {
  int exit_code = 0;
  std::string why;  // logged as an error when not empty
  bool start() const { return exit_code == 0; }
};

// Waits for the start. `readers_matched()`: how many agents matched both
// the command and the threat writers. `joined`: when the station joined.
StartVerdict wait_for_start(dds::Node& node, ReportCollector& collector, const std::function<int()>& readers_matched,
                            const StartGateOptions& options, std::chrono::steady_clock::time_point joined,
                            const std::atomic<bool>& interrupted);

// The domain is another mission's, there first (Node::older_missions): nothing was flown.
constexpr int kExitDomainInUse = 4;

}  // namespace formation::ground_station
