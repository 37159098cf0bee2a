#include "dashboard.h"

#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "dashboard_assets.h"
#include "request_guard.h"

namespace formation::ground_station {

namespace {

constexpr size_t kMaxCommandBytes = 4096;

std::string page() {
  std::string html = assets::kDashboardHtml;
  const auto put = [&](const std::string& mark, const char* text) {
    const size_t at = html.find(mark);
    if (at == std::string::npos) throw std::logic_error("dashboard.html lacks " + mark);
    html.replace(at, mark.size(), text);
  };
  put("/*@DASHBOARD_CSS@*/", assets::kDashboardCss);
  put("//@MAP_JS@", assets::kMapJs);
  put("//@DASHBOARD_JS@", assets::kDashboardJs);
  return html;
}

std::string json_error(const std::string& key, const std::string& text) {
  return nlohmann::json({{key, text}}).dump();
}

}  // namespace

std::optional<std::string> check_dashboard_options(const DashboardOptions& o) {
  if (o.port < 0 || o.port > 65535) return "--dashboard-port " + std::to_string(o.port) + ": expected 0 to 65535";
  if (o.host.empty()) return std::string("--dashboard-host: empty");
  if (o.open && !o.token.empty()) return std::string("--dashboard-open and --dashboard-token: choose one");
  if (o.open && !is_loopback(o.host))
    return "--dashboard-open with --dashboard-host " + o.host +
           ": not a loopback address, and anyone who reaches it could command the mission";
  for (char c : o.token)
    if (c <= ' ' || c > '~') return std::string("--dashboard-token: printable ASCII without spaces only");
  return std::nullopt;
}

Dashboard::Dashboard(const DashboardOptions& options, nlohmann::json scenario, CommandSink sink)
    : options_(options), scenario_(scenario.dump()), sink_(std::move(sink)), server_(std::make_unique<httplib::Server>()) {
  if (options_.token.empty() && !options_.open) options_.token = random_token();
  auto& s = *server_;
  // Few threads: one page or two poll it, and the station's own work comes first.
  s.new_task_queue = [] { return new httplib::ThreadPool(3); };
  s.set_payload_max_length(kMaxCommandBytes);
  s.set_keep_alive_max_count(100);
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const std::string foreign = foreign_request(req.get_header_value("Host"), req.get_header_value("Origin"),
                                                req.get_header_value("Sec-Fetch-Site"));
    if (!foreign.empty()) {
      res.status = 403;
      res.set_content(json_error("error", foreign), "application/json");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (authorised(req.get_header_value("Authorization"), req.get_param_value("token")))
      return httplib::Server::HandlerResponse::Unhandled;
    res.status = 401;
    res.set_content(json_error("error", "a token is required (Authorization: Bearer TOKEN or ?token=TOKEN)"),
                    "application/json");
    return httplib::Server::HandlerResponse::Handled;
  });
  const std::string html = page();
  s.Get("/", [html](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(html, "text/html; charset=utf-8");
  });
  s.Get("/api/scenario", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(scenario_, "application/json");
  });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    std::lock_guard lock(mutex_);
    res.set_content(state_, "application/json");
  });
  s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string& line = req.body;
    std::string refusal;
    if (line.find_first_of("\r\n") != std::string::npos) refusal = "one command per request (no line breaks)";
    else refusal = sink_(line);
    if (refusal.empty()) {
      res.status = 202;
      res.set_content(nlohmann::json({{"queued", line}}).dump(), "application/json");
    } else {
      res.status = 422;
      res.set_content(nlohmann::json({{"refused", refusal}, {"command", line}}).dump(), "application/json");
    }
  });
  port_ = options_.port == 0 ? s.bind_to_any_port(options_.host) : (s.bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port_ <= 0)
    throw std::runtime_error("dashboard: cannot listen on " + options_.host + ":" + std::to_string(options_.port));
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // Serving before the constructor returns: a stop() that came before the
  // server's loop started would be lost, and the loop never end.
  for (int i = 0; i < 5000 && !server_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!server_->is_running()) {
    server_->stop();
    thread_.join();
    throw std::runtime_error("dashboard: the server on " + url() + " did not start");
  }
}

Dashboard::~Dashboard() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

bool Dashboard::authorised(const std::string& header, const std::string& query) const {
  return carries_secret(options_.token, header, query);
}

std::string Dashboard::foreign_request(const std::string& host, const std::string& origin,
                                       const std::string& fetch_site) const {
  return ground_station::foreign_request(options_.host, port_, host, origin, fetch_site);
}

void Dashboard::publish(nlohmann::json state) {
  std::string text = state.dump();
  std::lock_guard lock(mutex_);
  state_ = std::move(text);
}

std::string Dashboard::url() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + options_.host + "]" : options_.host) + ":" + std::to_string(port_) + "/";
}

std::string Dashboard::page_url() const { return options_.token.empty() ? url() : url() + "?token=" + options_.token; }

}  // namespace formation::ground_station
