#pragma once
// A live Foxglove connection: the ground station serves the Foxglove
// WebSocket protocol (foxglove.websocket.v1, websocketpp over asio), so that
// Foxglove (or any client of the protocol) shows the mission as it flies,
// with the channels of the recording (docs/recording.md, "Live").
//
// The same rules as the dashboard (dashboard.h): bound to 127.0.0.1 unless
// asked otherwise; every connection must carry the dashboard's secret
// (`?token=T` in the address, or `Authorization: Bearer T`), name this
// server in its Host header, and, when it comes from a browser page, come
// from an origin the operator allowed. A connection that fails any of
// these is refused before the WebSocket opens (401 or 403).
//
// JSON messages with JSON schemas; a client subscribes to channels and gets
// each message as it is published (binary "message data" frames: opcode 1,
// subscription id, time in ns, the JSON).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace formation::ground_station {

struct FoxgloveOptions {
  std::string host = "127.0.0.1";
  int port = 0;                              // 0: any free port (printed at start)
  std::string token;                         // required of every connection; empty: none (loopback only)
  std::vector<std::string> allowed_origins;  // browser origins allowed besides none at all
};

class FoxgloveBridge {
 public:
  // Binds and starts serving; throws std::runtime_error when it cannot.
  // `name` is the server's name in its serverInfo.
  FoxgloveBridge(const FoxgloveOptions& options, const std::string& name);
  ~FoxgloveBridge();
  FoxgloveBridge(const FoxgloveBridge&) = delete;
  FoxgloveBridge& operator=(const FoxgloveBridge&) = delete;

  // A channel (advertised to every client, now and later); its id.
  int add_channel(const std::string& topic, const std::string& schema_name, const std::string& json_schema);
  // One message on `channel`, to every client subscribed to it.
  void publish(int channel, std::uint64_t time_ns, const std::string& json);
  // ws://host:port/ (the address to give a client, with ?token=T).
  std::string url() const;
  // Clients connected now.
  int clients() const;

 private:
  class Server;
  std::unique_ptr<Server> server_;
};

}  // namespace formation::ground_station
