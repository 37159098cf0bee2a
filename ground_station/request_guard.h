#pragma once
// What the station's servers (the dashboard, the Foxglove bridge) ask of
// every request before anything else sees it: the operator's secret, a
// Host header that names this server (a page that rebinds its own name to
// 127.0.0.1 is refused), and no other web page behind it.

#include <string>
#include <vector>

namespace formation::ground_station {

bool is_loopback(const std::string& host);

// 128 bits from the kernel's random source, as 32 hex digits.
std::string random_token();

// Whether a request carries `token` (`Authorization: Bearer T`, or T as the
// query's token); any request does when `token` is empty. Compared in time
// that says nothing of where a guess went wrong.
bool carries_secret(const std::string& token, const std::string& authorization, const std::string& query_token);

// Why a request to the server bound at `bound_host`:`port` must be refused
// (403), or "": its Host header names another server; or it comes from a
// browser page whose Origin is not "http://" + Host nor one of
// `allowed_origins`; or, with no Origin, the browser says it is another
// site's (Sec-Fetch-Site).
std::string foreign_request(const std::string& bound_host, int port, const std::string& host, const std::string& origin,
                            const std::string& fetch_site, const std::vector<std::string>& allowed_origins = {});

}  // namespace formation::ground_station
