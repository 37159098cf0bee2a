#pragma once
// The ground station's live dashboard: a page served over HTTP (cpp-httplib)
// with the map updating every step, links coloured by state, threats,
// events, step and real-time factor, and a command line whose text goes to
// the same parser and queue as stdin (docs/report.md, "Dashboard").
//
// Bound to 127.0.0.1 unless asked otherwise. Every request must carry the
// dashboard's secret (`Authorization: Bearer T`, or `?token=T` for the page
// itself): without it, 401 and nothing changes. The secret is the
// operator's --dashboard-token, else a random one made per run and printed
// in the page's address in the log (as Jupyter does); only an explicit
// --dashboard-open on a loopback address serves without one. Whatever the
// secret, a request must name this server in its Host header (a page that
// rebinds its own name to 127.0.0.1 is refused) and, when it comes from a
// browser page, come from the dashboard's own origin (Origin, Sec-Fetch-Site):
// another web page open in the operator's browser can neither command the
// mission nor read its state.

#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "request_guard.h"

namespace httplib {
class Server;
}

namespace formation::ground_station {

struct DashboardOptions {
  std::string host = "127.0.0.1";
  int port = 0;        // 0: any free port (printed at start)
  std::string token;   // empty: a random one per run, unless `open`
  bool open = false;   // serve without a secret (loopback only, asked for explicitly)
};

// Why these options cannot serve, or nullopt.
std::optional<std::string> check_dashboard_options(const DashboardOptions& options);

class Dashboard {
 public:
  // A line from the page: the refusal ("" when queued). Called on the
  // server's threads.
  using CommandSink = std::function<std::string(const std::string& line)>;

  // Binds and starts serving; throws std::runtime_error when it cannot bind.
  Dashboard(const DashboardOptions& options, nlohmann::json scenario, CommandSink sink);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // The state the page shows from now on (one per step).
  void publish(nlohmann::json state);
  std::string url() const;
  // The address to open: url() with ?token= when there is a secret.
  std::string page_url() const;
  const std::string& token() const { return options_.token; }

 private:
  bool authorised(const std::string& header, const std::string& query) const;
  // Why a request must be refused before any route sees it (403), or "".
  std::string foreign_request(const std::string& host, const std::string& origin, const std::string& fetch_site) const;

  DashboardOptions options_;
  int port_ = 0;
  std::string scenario_;  // serialized once
  CommandSink sink_;
  mutable std::mutex mutex_;
  std::string state_ = "{}";
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
};

}  // namespace formation::ground_station
