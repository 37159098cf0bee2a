#include "request_guard.h"

#include <sys/random.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace formation::ground_station {

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string random_token() {
  unsigned char bytes[16];
  size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) throw std::runtime_error("no random bytes for a token");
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

namespace {
// Equal length and every byte compared.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}
}  // namespace

bool carries_secret(const std::string& token, const std::string& authorization, const std::string& query_token) {
  if (token.empty()) return true;
  const std::string bearer = "Bearer ";
  if (authorization.rfind(bearer, 0) == 0 && same_secret(authorization.substr(bearer.size()), token)) return true;
  return same_secret(query_token, token);
}

std::string foreign_request(const std::string& bound_host, int port, const std::string& host, const std::string& origin,
                            const std::string& fetch_site, const std::vector<std::string>& allowed_origins) {
  // The names this server answers to: its address, and for loopback the
  // usual loopback names, each with its port.
  std::string suffix = ":";
  suffix.append(std::to_string(port));
  std::string bound = bound_host;
  if (bound.find(':') != std::string::npos) bound = std::string("[").append(bound_host).append("]");
  std::vector<std::string> names{bound.append(suffix)};
  if (is_loopback(bound_host))
    for (const char* name : {"127.0.0.1", "localhost", "[::1]"}) names.push_back(std::string(name).append(suffix));
  if (std::find(names.begin(), names.end(), host) == names.end())
    return "Host '" + host + "' is not this server's address";
  if (!origin.empty()) {
    if (origin == "http://" + host || std::find(allowed_origins.begin(), allowed_origins.end(), origin) != allowed_origins.end())
      return {};
    return "a request from another web page (Origin " + origin + ") is refused";
  }
  if (fetch_site == "cross-site" || fetch_site == "same-site")
    return "a request from another web page (Sec-Fetch-Site " + fetch_site + ") is refused";
  return {};
}

}  // namespace formation::ground_station
