// The dashboard's HTTP contract on a real server (cpp-httplib on
// 127.0.0.1, a free port): the secret, the Host and Origin checks, the
// command path and its refusals. The page in a browser: tests/web/dashboard_page_test.cjs.

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <regex>

#include "dashboard.h"

using formation::ground_station::Dashboard;
using formation::ground_station::DashboardOptions;

namespace {

int port_of(const Dashboard& d) {
  std::smatch m;
  const std::string url = d.url();
  EXPECT_TRUE(std::regex_search(url, m, std::regex(R"(:(\d+)/$)"))) << url;
  return std::stoi(m[1]);
}

}  // namespace

TEST(DashboardOptions, OnlyALoopbackDashboardMayBeOpenedWithoutASecret) {
  DashboardOptions o;
  EXPECT_FALSE(check_dashboard_options(o));
  o.host = "0.0.0.0";
  EXPECT_FALSE(check_dashboard_options(o));  // with the per-run secret
  o.open = true;
  ASSERT_TRUE(check_dashboard_options(o));
  EXPECT_NE(check_dashboard_options(o)->find("not a loopback address"), std::string::npos);
  o.host = "127.0.0.1";
  EXPECT_FALSE(check_dashboard_options(o));
  o.token = "s3cret";
  ASSERT_TRUE(check_dashboard_options(o));
  EXPECT_NE(check_dashboard_options(o)->find("choose one"), std::string::npos);
  o.open = false;
  EXPECT_FALSE(check_dashboard_options(o));
  o.token = "two words";
  EXPECT_TRUE(check_dashboard_options(o));
  o = DashboardOptions{};
  o.port = 70000;
  EXPECT_TRUE(check_dashboard_options(o));
}

TEST(Dashboard, WithoutATokenGivenItMakesARandomOneAndRequiresIt) {
  std::atomic<int> commands{0};
  const auto sink = [&](const std::string&) {
    ++commands;
    return std::string();
  };
  Dashboard a(DashboardOptions{}, {{"name", "x"}}, sink), b(DashboardOptions{}, {{"name", "x"}}, sink);
  EXPECT_TRUE(std::regex_match(a.token(), std::regex("[0-9a-f]{32}"))) << a.token();
  EXPECT_NE(a.token(), b.token());
  EXPECT_EQ(a.page_url(), a.url() + "?token=" + a.token());
  httplib::Client client("127.0.0.1", port_of(a));
  for (const char* path : {"/", "/api/state", "/api/scenario"}) {
    const auto r = client.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  auto post = client.Post("/api/command", "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 401);
  post = client.Post(("/api/command?token=" + b.token()).c_str(), "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 401);  // another run's secret
  EXPECT_EQ(commands, 0);
  post = client.Post(("/api/command?token=" + a.token()).c_str(), "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 202);
  EXPECT_EQ(commands, 1);
}

TEST(Dashboard, ARequestFromAnotherOriginOrForAnotherHostIsRefusedWhateverItCarries) {
  std::atomic<int> commands{0};
  DashboardOptions o;
  o.token = "t0ken";
  Dashboard d(o, {{"name", "x"}}, [&](const std::string&) {
    ++commands;
    return std::string();
  });
  const int port = port_of(d);
  const std::string self = "127.0.0.1:" + std::to_string(port);
  httplib::Client client("127.0.0.1", port);
  const auto post = [&](httplib::Headers headers) {
    headers.emplace("Authorization", "Bearer t0ken");
    return client.Post("/api/command", headers, "kill 3", "text/plain");
  };
  // Another web page in the operator's browser (a no-cors POST carries its Origin).
  auto r = post({{"Origin", "http://127.0.0.1:8000"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("another web page"), std::string::npos);
  r = post({{"Origin", "null"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  r = post({{"Sec-Fetch-Site", "cross-site"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  // A name rebound to 127.0.0.1 (DNS rebinding): same origin to the page, another Host.
  r = post({{"Host", "evil.example:" + std::to_string(port)}, {"Origin", "http://evil.example:" + std::to_string(port)}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("not this server's address"), std::string::npos);
  const auto state = client.Get("/api/state", {{"Authorization", "Bearer t0ken"}, {"Origin", "http://127.0.0.1:8000"}});
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, 403);
  EXPECT_EQ(state->body.find("step"), std::string::npos);
  EXPECT_EQ(commands, 0);
  // The dashboard's own page: its origin, its Host, any loopback name.
  r = post({{"Origin", "http://" + self}, {"Sec-Fetch-Site", "same-origin"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  r = post({{"Host", "localhost:" + std::to_string(port)}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  EXPECT_EQ(commands, 2);
}

TEST(Dashboard, AnOpenDashboardNeedsNoSecretButStillRefusesOtherOrigins) {
  std::atomic<int> commands{0};
  DashboardOptions o;
  o.open = true;
  Dashboard d(o, {{"name", "x"}}, [&](const std::string&) {
    ++commands;
    return std::string();
  });
  EXPECT_TRUE(d.token().empty());
  EXPECT_EQ(d.page_url(), d.url());
  httplib::Client client("127.0.0.1", port_of(d));
  auto r = client.Post("/api/command", httplib::Headers{{"Origin", "http://127.0.0.1:1"}}, "kill 3", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  r = client.Post("/api/command", "kill 3", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  EXPECT_EQ(commands, 1);
}

TEST(Dashboard, WithATokenEveryRequestWithoutItGets401AndChangesNothing) {
  std::atomic<int> commands{0};
  DashboardOptions o;
  o.token = "t0ken";
  Dashboard d(o, {{"name", "x"}}, [&](const std::string&) {
    ++commands;
    return std::string();
  });
  d.publish({{"step", 4}});
  httplib::Client client("127.0.0.1", port_of(d));
  for (const char* path : {"/", "/api/state", "/api/scenario", "/api/state?token=wrong"}) {
    const auto r = client.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  auto post = client.Post("/api/command", "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 401);
  post = client.Post("/api/command", httplib::Headers{{"Authorization", "Bearer t0ke"}}, "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 401);
  EXPECT_EQ(commands, 0);
  // With it.
  const httplib::Headers bearer{{"Authorization", "Bearer t0ken"}};
  auto state = client.Get("/api/state", bearer);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, 200);
  EXPECT_EQ(nlohmann::json::parse(state->body)["step"], 4);
  const auto page = client.Get("/?token=t0ken");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("FormationMap"), std::string::npos);
  post = client.Post("/api/command", bearer, "kill 3", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 202);
  EXPECT_EQ(commands, 1);
}

TEST(Dashboard, ACommandIsPassedOnAndItsRefusalReturned) {
  std::vector<std::string> seen;
  std::mutex m;
  DashboardOptions open;
  open.open = true;
  Dashboard d(open, {{"name", "x"}}, [&](const std::string& line) {
    std::lock_guard lock(m);
    seen.push_back(line);
    return line == "kill x" ? std::string("dashboard command 1: kill: expected a UAV id") : std::string();
  });
  httplib::Client client("127.0.0.1", port_of(d));
  auto r = client.Post("/api/command", "kill x", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_EQ(nlohmann::json::parse(r->body)["refused"], "dashboard command 1: kill: expected a UAV id");
  r = client.Post("/api/command", "cut 1 2\nkill 3", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);  // one line per request, refused before the parser
  r = client.Post("/api/command", std::string(5000, 'a'), "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);  // over the payload limit
  std::lock_guard lock(m);
  EXPECT_EQ(seen, std::vector<std::string>{"kill x"});
}
