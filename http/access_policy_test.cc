#include "http/access_policy.h"

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "http/server.h"

namespace tagfleet::http {
namespace {

class AccessPolicyTest : public ::testing::Test {
 protected:
  void Start(AccessOptions options) {
    ServerOptions server_options;
    server_options.listen = {"127.0.0.1", 0};
    server_ = std::make_unique<Server>(server_options);
    policy_ = std::make_unique<AccessPolicy>(std::move(options));
    policy_->Install(server_->routes());
    for (const char* path : {"/api/x", "/open"}) {
      server_->routes().Get(path, [](const httplib::Request&, httplib::Response& res) {
        ReplyJson(res, 200, {{"ok", true}});
      });
    }
    ASSERT_TRUE(server_->Start().ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
  }
  void TearDown() override {
    if (server_) server_->Stop();
  }
  std::unique_ptr<Server> server_;
  std::unique_ptr<AccessPolicy> policy_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(AccessPolicyTest, RateLimitAnswers429WithRetryAfter) {
  Start({.tokens = std::nullopt,
         .protected_prefix = "/",
         .cors_origin = "",
         .rate_limit = RateLimitOptions{.rate_per_s = 0.5, .burst = 3, .max_keys = 8}});
  for (int i = 0; i < 3; ++i) EXPECT_EQ(client_->Get("/open")->status, 200) << i;
  const auto res = client_->Get("/open");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 429);
  EXPECT_EQ(res->get_header_value("Retry-After"), "2");
  EXPECT_EQ(res->get_header_value("Connection"), "close");
  const auto body = nlohmann::json::parse(res->body);
  EXPECT_EQ(body["status"], "rate_limited");
  EXPECT_EQ(body["message"], "too many requests from 127.0.0.1; retry later");
  EXPECT_EQ(policy_->rate_limited(), 1u);
}

TEST_F(AccessPolicyTest, CorsOnlyWhenConfigured) {
  Start({});
  auto res = client_->Get("/open", {{"Origin", "https://evil.example"}});
  ASSERT_TRUE(res);
  EXPECT_FALSE(res->has_header("Access-Control-Allow-Origin"));
  res = client_->Options(
      "/api/x", {{"Origin", "https://evil.example"}, {"Access-Control-Request-Method", "GET"}});
  ASSERT_TRUE(res);
  EXPECT_FALSE(res->has_header("Access-Control-Allow-Origin"));
}

TEST_F(AccessPolicyTest, CorsPreflightIsAnsweredBeforeTheTokenCheck) {
  auto tokens = BearerTokens::Parse("ops 0123456789abcdef\n", "t");
  ASSERT_TRUE(tokens.ok());
  Start({.tokens = std::move(*tokens),
         .protected_prefix = "/api/",
         .cors_origin = "https://dash.example",
         .rate_limit = std::nullopt});
  auto res = client_->Options(
      "/api/x", {{"Origin", "https://dash.example"}, {"Access-Control-Request-Method", "GET"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 204);
  EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "https://dash.example");
  EXPECT_EQ(res->get_header_value("Access-Control-Allow-Methods"), "GET, POST, OPTIONS");
  EXPECT_EQ(res->get_header_value("Access-Control-Allow-Headers"), "Authorization, Content-Type");
  res = client_->Get("/api/x");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  EXPECT_EQ(res->get_header_value("WWW-Authenticate"), "Bearer");
  EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "https://dash.example");
  EXPECT_EQ(nlohmann::json::parse(res->body)["status"], "unauthenticated");
  res = client_->Get("/api/x", {{"Authorization", "Bearer 0123456789abcdef"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(client_->Get("/open")->status, 200);  // Outside the protected prefix.
}

}  // namespace
}  // namespace tagfleet::http
