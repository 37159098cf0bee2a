// The Foxglove WebSocket protocol (foxglove.websocket.v1), server side:
// serverInfo and advertise on open, subscribe and unsubscribe from the
// client, message data frames out. Built as C++17: websocketpp 0.8 does not
// compile as C++20.
#define ASIO_STANDALONE
#include "foxglove_bridge.h"

#include <spdlog/spdlog.h>

#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "request_guard.h"

namespace formation::ground_station {

namespace {
constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageData = 0x01;  // binary opcode
// A client that does not read is cut off rather than let its queue grow
// without bound at the station.
constexpr size_t kMaxQueuedBytes = 64u << 20;
constexpr size_t kMaxClientMessage = 64u << 10;

std::string query_value(const std::string& query, const std::string& key) {
  size_t at = 0;
  while (at <= query.size()) {
    const size_t end = std::min(query.find('&', at), query.size());
    const std::string pair = query.substr(at, end - at);
    if (pair.rfind(key + "=", 0) == 0) return pair.substr(key.size() + 1);
    at = end + 1;
  }
  return {};
}
}  // namespace

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

class FoxgloveBridge::Server {
 public:
  Server(const FoxgloveOptions& options, std::string name) : options_(options), name_(std::move(name)) {
    ws_.clear_access_channels(websocketpp::log::alevel::all);
    ws_.clear_error_channels(websocketpp::log::elevel::all);
    ws_.init_asio();
    ws_.set_reuse_addr(true);
    ws_.set_max_message_size(kMaxClientMessage);
    ws_.set_validate_handler([this](Hdl h) { return validate(h); });
    ws_.set_open_handler([this](Hdl h) { on_open(h); });
    ws_.set_close_handler([this](Hdl h) { forget(h); });
    ws_.set_fail_handler([this](Hdl h) { forget(h); });
    ws_.set_message_handler([this](Hdl h, WsServer::message_ptr m) { on_message(h, m); });
    asio::error_code ec;
    const auto address = asio::ip::make_address(options_.host, ec);
    if (ec) throw std::runtime_error("--foxglove-host " + options_.host + ": not an IP address");
    ws_.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(options_.port)), ec);
    if (ec) throw std::runtime_error("Foxglove bridge: cannot listen on " + options_.host + ":" +
                                     std::to_string(options_.port) + ": " + ec.message());
    ws_.start_accept(ec);
    if (ec) throw std::runtime_error("Foxglove bridge: cannot accept: " + ec.message());
    port_ = ws_.get_local_endpoint(ec).port();
    thread_ = std::thread([this] {
      try {
        ws_.run();
      } catch (const std::exception& e) {
        spdlog::error("Foxglove bridge stopped: {}", e.what());
      }
    });
  }

  ~Server() {
    // Closed on the server's own thread, then its loop ends.
    asio::post(ws_.get_io_service(), [this] {
      asio::error_code ec;
      ws_.stop_listening(ec);
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [hdl, subs] : clients_) {
        (void)subs;
        websocketpp::lib::error_code close_ec;
        ws_.close(hdl, websocketpp::close::status::going_away, "the ground station stops", close_ec);
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ws_.stop();
    if (thread_.joinable()) thread_.join();
  }

  int add_channel(const std::string& topic, const std::string& schema_name, const std::string& schema) {
    nlohmann::json channel;
    std::vector<Hdl> to;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const int id = static_cast<int>(channels_.size()) + 1;
      channel = {{"id", id}, {"topic", topic}, {"encoding", "json"}, {"schemaName", schema_name},
                 {"schema", schema}, {"schemaEncoding", "jsonschema"}};
      channels_.push_back(channel);
      for (const auto& [hdl, subs] : clients_) (void)subs, to.push_back(hdl);
    }
    const std::string advertise = nlohmann::json({{"op", "advertise"}, {"channels", {channel}}}).dump();
    for (const auto& hdl : to) send_text(hdl, advertise);
    return channel["id"].get<int>();
  }

  void publish(int channel, std::uint64_t time_ns, const std::string& json) {
    std::vector<std::pair<Hdl, std::uint32_t>> to;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [hdl, subs] : clients_)
        for (const auto& [sub, ch] : subs)
          if (ch == channel) to.emplace_back(hdl, sub);
    }
    for (const auto& [hdl, sub] : to) {
      std::string frame(1 + 4 + 8, '\0');
      frame[0] = static_cast<char>(kMessageData);
      for (int b = 0; b < 4; ++b) frame[1 + b] = static_cast<char>((sub >> (8 * b)) & 0xff);
      for (int b = 0; b < 8; ++b) frame[5 + b] = static_cast<char>((time_ns >> (8 * b)) & 0xff);
      frame += json;
      send(hdl, frame, websocketpp::frame::opcode::binary);
    }
  }

  std::string url() const { return "ws://" + options_.host + ":" + std::to_string(port_) + "/"; }
  int clients() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(clients_.size());
  }

 private:
  bool validate(Hdl h) {
    const auto con = ws_.get_con_from_hdl(h);
    const auto& asked = con->get_requested_subprotocols();
    if (std::find(asked.begin(), asked.end(), kSubprotocol) == asked.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body(std::string("expected the WebSocket subprotocol ") + kSubprotocol + "\n");
      return false;
    }
    const std::string foreign = foreign_request(options_.host, port_, con->get_request_header("Host"),
                                                con->get_request_header("Origin"),
                                                con->get_request_header("Sec-Fetch-Site"), options_.allowed_origins);
    if (!foreign.empty()) {
      con->set_status(websocketpp::http::status_code::forbidden);
      con->set_body(foreign + "\n");
      spdlog::warn("Foxglove bridge: a connection refused: {}", foreign);
      return false;
    }
    if (!carries_secret(options_.token, con->get_request_header("Authorization"),
                        query_value(con->get_uri()->get_query(), "token"))) {
      con->set_status(websocketpp::http::status_code::unauthorized);
      con->set_body("a token is required (ws://HOST:PORT/?token=TOKEN or Authorization: Bearer TOKEN)\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  }

  void on_open(Hdl h) {
    nlohmann::json channels = nlohmann::json::array();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      clients_[h];
      channels = channels_;
    }
    send_text(h, nlohmann::json({{"op", "serverInfo"},
                                 {"name", name_},
                                 {"capabilities", nlohmann::json::array()},
                                 {"supportedEncodings", nlohmann::json::array()},
                                 {"metadata", nlohmann::json::object()}})
                     .dump());
    send_text(h, nlohmann::json({{"op", "advertise"}, {"channels", channels}}).dump());
  }

  void forget(Hdl h) {
    std::lock_guard<std::mutex> lock(mutex_);
    clients_.erase(h);
  }

  // subscribe {subscriptions: [{id, channelId}]}, unsubscribe
  // {subscriptionIds: [...]}; anything else is answered with a status
  // message and otherwise ignored.
  void on_message(Hdl h, const WsServer::message_ptr& m) {
    nlohmann::json j = nlohmann::json::parse(m->get_payload(), nullptr, false);
    const std::string op = j.is_object() && j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : "";
    std::string problem;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = clients_.find(h);
      if (it == clients_.end()) return;
      if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
        for (const auto& s : j["subscriptions"]) {
          if (!s.is_object() || !s.contains("id") || !s["id"].is_number_unsigned() || !s.contains("channelId") ||
              !s["channelId"].is_number_integer()) {
            problem = "a subscription needs an unsigned id and a channelId";
            continue;
          }
          const int channel = s["channelId"].get<int>();
          if (channel < 1 || channel > static_cast<int>(channels_.size())) {
            problem = "no channel " + std::to_string(channel);
            continue;
          }
          it->second[s["id"].get<std::uint32_t>()] = channel;
        }
      } else if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
        for (const auto& id : j["subscriptionIds"])
          if (id.is_number_unsigned()) it->second.erase(id.get<std::uint32_t>());
      } else {
        problem = op.empty() ? "not a JSON message with an op" : "op '" + op + "' is not served here";
      }
    }
    if (!problem.empty())
      send_text(h, nlohmann::json({{"op", "status"}, {"level", 1}, {"message", problem}}).dump());
  }

  void send_text(Hdl h, const std::string& text) { send(h, text, websocketpp::frame::opcode::text); }

  // On the server's thread: websocketpp's connections are not to be
  // written from another.
  void send(Hdl h, std::string payload, websocketpp::frame::opcode::value opcode) {
    asio::post(ws_.get_io_service(), [this, h, payload = std::move(payload), opcode] {
      websocketpp::lib::error_code ec;
      const auto con = ws_.get_con_from_hdl(h, ec);
      if (ec) return;
      if (con->get_buffered_amount() > kMaxQueuedBytes) {
        spdlog::warn("Foxglove bridge: a client {} reads too slowly; closing it", con->get_remote_endpoint());
        con->close(websocketpp::close::status::policy_violation, "too slow", ec);
        return;
      }
      con->send(payload, opcode);
    });
  }

  FoxgloveOptions options_;
  std::string name_;
  WsServer ws_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  nlohmann::json channels_ = nlohmann::json::array();
  std::map<Hdl, std::map<std::uint32_t, int>, std::owner_less<Hdl>> clients_;  // subscription id -> channel
};

FoxgloveBridge::FoxgloveBridge(const FoxgloveOptions& options, const std::string& name)
    : server_(std::make_unique<Server>(options, name)) {}
FoxgloveBridge::~FoxgloveBridge() = default;
int FoxgloveBridge::add_channel(const std::string& topic, const std::string& schema_name,
                                const std::string& json_schema) {
  return server_->add_channel(topic, schema_name, json_schema);
}
void FoxgloveBridge::publish(int channel, std::uint64_t time_ns, const std::string& json) {
  server_->publish(channel, time_ns, json);
}
std::string FoxgloveBridge::url() const { return server_->url(); }
int FoxgloveBridge::clients() const { return server_->clients(); }

}  // namespace formation::ground_station
