#pragma once
// The ground station's live dashboard: a page served over HTTP (cpp-httplib)
// with the map updating every step, links coloured by state, threats,
// events, step and real-time factor, and a command line whose text goes to
// the same parser and queue as stdin (docs/report.md, "Dashboard").
//
// Bound to 127.0.0.1 unless asked otherwise; any other address needs a
// token. With a token every request must carry it (`Authorization: Bearer
// T`, or `?token=T` for the page itself): without it, 401 and nothing changes.

#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

namespace httplib {
class Server;
}

namespace formation::ground_station {

struct DashboardOptions {
  std::string host = "127.0.0.1";
  int port = 0;        // 0: any free port (printed at start)
  std::string token;   // empty: none (loopback only)
};

bool is_loopback(const std::string& host);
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

 private:
  bool authorised(const std::string& header, const std::string& query) const;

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
