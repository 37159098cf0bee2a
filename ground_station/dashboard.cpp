#include "dashboard.h"

#include <httplib.h>

#include <sys/random.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "dashboard_assets.h"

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

// Equal length and every byte compared, so the time says nothing of where
// a guess went wrong.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// 128 bits from the kernel's random source, as 32 hex digits.
std::string random_token() {
  unsigned char bytes[16];
  size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) throw std::runtime_error("dashboard: no random bytes for its token");
    got += static_cast<size_t>(n);
  }
  std::string hex;
  char two[3];
  for (unsigned char b : bytes) {
    std::snprintf(two, sizeof two, "%02x", b);
    hex += two;
  }
  return hex;
}

std::string json_error(const std::string& key, const std::string& text) {
  return nlohmann::json({{key, text}}).dump();
}

}  // namespace

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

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
  if (options_.token.empty()) return true;
  const std::string bearer = "Bearer ";
  if (header.rfind(bearer, 0) == 0 && same_secret(header.substr(bearer.size()), options_.token)) return true;
  return same_secret(query, options_.token);
}

std::string Dashboard::foreign_request(const std::string& host, const std::string& origin,
                                       const std::string& fetch_site) const {
  // The names this server answers to: its address, and for loopback the
  // usual loopback names, each with its port.
  const std::string port = ":" + std::to_string(port_);
  std::vector<std::string> names{(options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host) +
                                 port};
  if (is_loopback(options_.host))
    for (const char* name : {"127.0.0.1", "localhost", "[::1]"}) names.push_back(name + port);
  bool known = false;
  for (const auto& name : names) known = known || host == name;
  if (!known) return "Host '" + host + "' is not this dashboard's address";
  if (!origin.empty() && origin != "http://" + host)
    return "a request from another web page (Origin " + origin + ") is refused";
  if (fetch_site == "cross-site" || fetch_site == "same-site")
    return "a request from another web page (Sec-Fetch-Site " + fetch_site + ") is refused";
  return {};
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
