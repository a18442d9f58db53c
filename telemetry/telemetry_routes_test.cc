#include "telemetry/telemetry_routes.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "http/server.h"
#include "telemetry/exposition_test_util.h"
#include "telemetry/http_endpoint.h"
#include "telemetry/prometheus_text.h"
#include "transport/status_counters.h"

namespace tagfleet::telemetry {
namespace {

using testing::FindSample;
using testing::ParseExposition;
namespace counters = transport::counters;

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

transport::StatusMsg Heartbeat(transport::NodeState state, uint64_t received) {
  transport::StatusMsg msg;
  msg.node = "mapper";
  msg.kind = transport::NodeKind::kMapper;
  msg.state = state;
  msg.stamp_s = Now();
  msg.detail = "robots 1";
  AddCounter(msg, counters::kInquiriesReceived, received);
  AddCounter(msg, counters::kHeldNow, 2);
  return msg;
}

class TelemetryRoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    http::ServerOptions options;
    options.listen = {"127.0.0.1", 0};
    options.worker_threads = 2;
    server_ = std::make_unique<http::Server>(options);
    MountTelemetryRoutes(server_->routes(), telemetry_);
    ASSERT_TRUE(server_->Start().ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
  }

  NodeTelemetry telemetry_{"mapper", transport::NodeKind::kMapper};
  std::unique_ptr<http::Server> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(TelemetryRoutesTest, MetricsServeTheLatestHeartbeatAndHistograms) {
  telemetry_.Publish(Heartbeat(transport::NodeState::kRunning, 10));
  telemetry_.Histogram(histograms::kDetectionSeconds).Observe(0.01);
  auto res = client_->Get(std::string(kMetricsPath));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), kExpositionContentType);
  auto parsed = ParseExposition(res->body);
  EXPECT_EQ(FindSample(parsed, "tagfleet_inquiries_received", {{"node", "mapper"}})->value, 10.0);
  EXPECT_EQ(parsed.type.at("tagfleet_held_now"), "gauge");
  EXPECT_EQ(FindSample(parsed, "tagfleet_detection_seconds_count")->value, 1.0);
  telemetry_.Publish(Heartbeat(transport::NodeState::kRunning, 25));
  res = client_->Get(std::string(kMetricsPath));
  ASSERT_TRUE(res);
  parsed = ParseExposition(res->body);
  EXPECT_EQ(FindSample(parsed, "tagfleet_inquiries_received")->value, 25.0);
}

TEST_F(TelemetryRoutesTest, HealthIsOkInEveryStateReadinessOnlyWhileRunning) {
  struct Case {
    transport::NodeState state;
    const char* name;
    int ready_status;
  };
  // Before any heartbeat: STARTING.
  auto res = client_->Get(std::string(kReadyPath));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_EQ(nlohmann::json::parse(res->body)["state"], "STARTING");
  EXPECT_TRUE(nlohmann::json::parse(res->body)["age_s"].is_null());
  for (const Case& c : {Case{transport::NodeState::kStarting, "STARTING", 503},
                        Case{transport::NodeState::kRunning, "RUNNING", 200},
                        Case{transport::NodeState::kDegraded, "DEGRADED", 503},
                        Case{transport::NodeState::kStopping, "STOPPING", 503}}) {
    telemetry_.Publish(Heartbeat(c.state, 1));
    res = client_->Get(std::string(kHealthPath));
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << c.name;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    const nlohmann::json health = nlohmann::json::parse(res->body);
    EXPECT_EQ(health["state"], c.name);
    EXPECT_EQ(health["node"], "mapper");
    EXPECT_EQ(health["kind"], "mapper");
    EXPECT_EQ(health["detail"], "robots 1");
    EXPECT_GE(health["age_s"].get<double>(), 0.0);
    EXPECT_LT(health["age_s"].get<double>(), 60.0);
    res = client_->Get(std::string(kReadyPath));
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, c.ready_status) << c.name;
    // The same body as /healthz (up to the heartbeat's age, which moved on).
    nlohmann::json ready = nlohmann::json::parse(res->body);
    nlohmann::json expected = health;
    ready.erase("age_s");
    expected.erase("age_s");
    EXPECT_EQ(ready, expected);
  }
}

TEST_F(TelemetryRoutesTest, HeartbeatsPublishedWhileScrapingAreNeverTorn) {
  // One heartbeat before the first scrape, whenever the publisher thread gets to run.
  telemetry_.Publish(Heartbeat(transport::NodeState::kRunning, 0));
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    // Thousands of heartbeats per scrape; the pause keeps a loaded machine's scheduler from
    // handing the lock to this loop alone and timing the scrapes out.
    for (uint64_t i = 0; !stop.load(); ++i) {
      telemetry_.Publish(Heartbeat(transport::NodeState::kRunning, i));
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  });
  for (int i = 0; i < 20; ++i) {
    const auto res = client_->Get(std::string(kMetricsPath));
    ASSERT_TRUE(res);
    const auto parsed = ParseExposition(res->body);
    EXPECT_NE(FindSample(parsed, "tagfleet_held_now"), nullptr);
  }
  stop = true;
  publisher.join();
}

TEST(HttpEndpointTest, StartsOnAFreePortAndWritesItToThePortFile) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("telemetry_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  HttpEndpointFlags flags{"127.0.0.1:0", (dir / "port").string()};
  const auto address = ParseHttpEndpoint(flags);
  ASSERT_TRUE(address.ok()) << address.status().ToString();
  ASSERT_TRUE(address->has_value());
  NodeTelemetry telemetry("agent-r1", transport::NodeKind::kAgent);
  auto server = StartTelemetryServer(**address, flags.port_file, telemetry);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  std::ifstream in(flags.port_file);
  int port = 0;
  in >> port;
  EXPECT_EQ(port, (*server)->port());
  httplib::Client client("127.0.0.1", port);
  const auto res = client.Get(std::string(kHealthPath));
  ASSERT_TRUE(res);
  EXPECT_EQ(nlohmann::json::parse(res->body)["node"], "agent-r1");
  (*server)->Stop();
  std::filesystem::remove_all(dir);
}

TEST(HttpEndpointTest, OffWithoutListenAndRefusesBadFlags) {
  auto none = ParseHttpEndpoint({});
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  EXPECT_EQ(ParseHttpEndpoint({"", "port.txt"}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseHttpEndpoint({"nohost", ""}).status().code(), StatusCode::kInvalidArgument);
  CLI::App app;
  HttpEndpointFlags flags;
  AddHttpEndpointFlags(app, &flags);
  const char* bad[] = {"prog", "--http-listen", "127.0.0.1:99999"};
  EXPECT_THROW(app.parse(3, const_cast<char**>(bad)), CLI::ValidationError);
  CLI::App app2;
  AddHttpEndpointFlags(app2, &flags);
  const char* good[] = {"prog", "--http-listen", "[::1]:0", "--http-port-file", "p"};
  app2.parse(5, const_cast<char**>(good));
  EXPECT_EQ(flags.listen, "[::1]:0");
  EXPECT_EQ(flags.port_file, "p");
}

}  // namespace
}  // namespace tagfleet::telemetry
