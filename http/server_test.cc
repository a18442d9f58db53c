#include "http/server.h"

#include <gtest/gtest.h>

#include <string>

namespace tagfleet::http {
namespace {

ServerOptions AnyPort() {
  ServerOptions options;
  options.listen = {"127.0.0.1", 0};
  options.max_body_bytes = 64;
  options.worker_threads = 2;
  return options;
}

TEST(ServerTest, ServesMountedRoutesOnAFreePort) {
  Server server(AnyPort());
  server.routes().Get("/hello", [](const httplib::Request&, httplib::Response& res) {
    ReplyJson(res, 200, {{"hello", "world"}});
  });
  ASSERT_TRUE(server.Start().ok());
  ASSERT_GT(server.port(), 0);
  httplib::Client client("127.0.0.1", server.port());
  const auto res = client.Get("/hello");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(nlohmann::json::parse(res->body)["hello"], "world");
  server.Stop();
  server.Stop();  // Idempotent.
}

TEST(ServerTest, UnknownPathsAndHandlerErrorsAnswerWithTheJsonErrorBody) {
  Server server(AnyPort());
  server.routes().Get("/boom", [](const httplib::Request&, httplib::Response&) {
    throw std::runtime_error("boom");
  });
  ASSERT_TRUE(server.Start().ok());
  httplib::Client client("127.0.0.1", server.port());
  auto res = client.Get("/nowhere");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_EQ(nlohmann::json::parse(res->body)["status"], "not_found");
  res = client.Get("/boom");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_EQ(nlohmann::json::parse(res->body)["status"], "internal");
}

TEST(ServerTest, RepliesUncompressedEvenToClientsThatAcceptBrotli) {
  Server server(AnyPort());
  const std::string big(100000, 'x');
  server.routes().Get("/big", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(big, "application/json");
  });
  ASSERT_TRUE(server.Start().ok());
  httplib::Client client("127.0.0.1", server.port());
  const auto res = client.Get("/big", {{"Accept-Encoding", "br, gzip, deflate"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->get_header_value("Content-Encoding"), "");
  EXPECT_EQ(res->body.size(), big.size());
}

TEST(ServerTest, RefusesBodiesAboveTheLimit) {
  Server server(AnyPort());
  bool called = false;
  server.routes().Post("/echo", [&](const httplib::Request&, httplib::Response& res) {
    called = true;
    res.status = 200;
  });
  ASSERT_TRUE(server.Start().ok());
  httplib::Client client("127.0.0.1", server.port());
  const auto res = client.Post("/echo", std::string(1000, 'x'), "text/plain");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_FALSE(called);
}

TEST(ServerTest, ABusyPortIsAnErrorNotACrash) {
  Server first(AnyPort());
  ASSERT_TRUE(first.Start().ok());
  ServerOptions same = AnyPort();
  same.listen.port = first.port();
  Server second(same);
  const Status status = second.Start();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot bind"), std::string::npos);
}

TEST(ListenAddressTest, ParsesHostPortAndBracketedIpv6) {
  auto a = ParseListenAddress("127.0.0.1:8080");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  auto b = ParseListenAddress("[::1]:0");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->host, "::1");
  EXPECT_EQ(b->ToString(), "[::1]:0");
}

TEST(ListenAddressTest, RefusesMalformedAddressesWithTheReason) {
  for (const char* bad :
       {"", "8080", "host:", ":80", "h:99999", "h:8o", "::1:80", "[::1]80", "a b:80"}) {
    const auto parsed = ParseListenAddress(bad);
    EXPECT_FALSE(parsed.ok()) << bad;
    EXPECT_NE(parsed.status().message().find("listen address"), std::string::npos) << bad;
  }
}

TEST(ListenAddressTest, LoopbackIsOnlyThisMachine) {
  EXPECT_TRUE(IsLoopback({"127.0.0.1", 80}));
  EXPECT_TRUE(IsLoopback({"127.0.0.2", 80}));
  EXPECT_TRUE(IsLoopback({"localhost", 80}));
  EXPECT_TRUE(IsLoopback({"::1", 80}));
  EXPECT_FALSE(IsLoopback({"0.0.0.0", 80}));
  EXPECT_FALSE(IsLoopback({"::", 80}));
  EXPECT_FALSE(IsLoopback({"192.168.1.4", 80}));
  EXPECT_FALSE(IsLoopback({"inventory.example", 80}));
}

}  // namespace
}  // namespace tagfleet::http
