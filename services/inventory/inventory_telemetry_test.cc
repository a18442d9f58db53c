// The inventory's telemetry as its HTTP front end will serve it: a service over DDS in one
// process, its routes on an in-process http::Server on a free port.
// Eigen (through the service's headers) before cpp-httplib, whose <resolv.h> defines `_res`.
#include "services/inventory/inventory_service.h"
// clang-format off
#include "http/server.h"
// clang-format on

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "services/inventory/inventory_client.h"
#include "telemetry/telemetry_routes.h"
#include "transport/status_counters.h"
#include "transport/test_support.h"

namespace tagfleet::inventory {
namespace {

using std::chrono::milliseconds;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::TagMapEntryMsg;
using transport::testing::Eventually;
using transport::testing::MakeParticipant;
using transport::testing::TestDomain;
using transport::testing::TestPartition;

constexpr milliseconds kTimeout{10000};

slam::Epc EpcOf(uint64_t n) { return *slam::Epc::Parse(fmt::format("E2801160600003{:010X}", n)); }

// The value of the sample `name{node="inv-t"}` in an exposition text, or -1.
double SampleValue(const std::string& text, const std::string& name) {
  const std::string key = name + "{node=\"inv-t\"} ";
  const size_t at = text.find("\n" + key);
  if (at == std::string::npos) return -1.0;
  return std::stod(text.substr(at + 1 + key.size()));
}

TEST(InventoryTelemetryTest, MetricsCountQueriesByKindAndStatusAndTimeThem) {
  transport::Participant participant = MakeParticipant();
  InventoryServiceOptions o;
  o.name = "inv-t";
  o.domain = TestDomain();
  o.partition = TestPartition();
  o.query_partition = TestPartition() + "-q";
  o.status_period = milliseconds(50);
  o.map_settle = milliseconds(0);
  StatusOr<std::unique_ptr<InventoryService>> service = InventoryService::Create(o);
  ASSERT_TRUE(service.ok()) << service.status().ToString();

  http::ServerOptions http_options;
  http_options.listen = {"127.0.0.1", 0};
  http::Server server(http_options);
  telemetry::MountTelemetryRoutes(server.routes(), (*service)->telemetry());
  ASSERT_TRUE(server.Start().ok());
  httplib::Client client("127.0.0.1", server.port());
  (*service)->Start();

  transport::PublisherOptions po;
  po.partition = TestPartition();
  auto map = transport::Publisher<TagMapEntryMsg>::Create(participant, po);
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->WaitForSubscribers(1, kTimeout).ok());
  for (uint64_t i = 0; i < 20; ++i) {
    TagMapEntryMsg e;
    e.epc = EpcOf(i);
    e.x_m = 0.5 * static_cast<double>(i);
    e.cov_xx_m2 = e.cov_yy_m2 = 0.02;
    e.n_reads = 3;
    e.last_seen_s = 100.0;
    e.last_robot = "r1";
    e.map_version = 1;
    const Status written = map->Write(e);
    ASSERT_TRUE(written.ok()) << written.ToString();
  }
  ASSERT_TRUE(Eventually([&] { return (*service)->stats().tags == 20; }, kTimeout));

  InventoryClientOptions co;
  co.partition = TestPartition() + "-q";
  StatusOr<InventoryClient> queries = InventoryClient::Create(participant, co);
  ASSERT_TRUE(queries.ok());
  InventoryRequestMsg where;
  where.kind = QueryKind::kWhere;
  where.limit = 1;
  InventoryRequestMsg near;
  near.kind = QueryKind::kNear;
  near.radius_m = 2.0;
  InventoryRequestMsg box;
  box.kind = QueryKind::kBox;
  box.x1_m = 3.0;
  box.y1_m = 1.0;
  // Two found, one not seen; a near and a box query.
  for (uint64_t n : {3u, 7u, 999u}) {
    where.epc = EpcOf(n);
    ASSERT_TRUE(queries->Query(where, kTimeout).ok());
  }
  ASSERT_TRUE(queries->Query(near, kTimeout).ok());
  ASSERT_TRUE(queries->Query(box, kTimeout).ok());

  std::string text;
  ASSERT_TRUE(Eventually(
      [&] {
        const auto res = client.Get(std::string(telemetry::kMetricsPath));
        if (!res || res->status != 200) return false;
        text = res->body;
        return SampleValue(text, "tagfleet_requests") == 5.0 &&
               SampleValue(text, "tagfleet_answered_ok") +
                       SampleValue(text, "tagfleet_not_found") ==
                   5.0 &&
               SampleValue(text, "tagfleet_query_seconds_count") == 5.0;
      },
      kTimeout))
      << text;
  EXPECT_EQ(SampleValue(text, "tagfleet_queries_where"), 3.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_queries_near"), 1.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_queries_box"), 1.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_answered_ok"), 4.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_not_found"), 1.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_tags"), 20.0);
  EXPECT_EQ(SampleValue(text, "tagfleet_query_seconds_count"), 5.0);
  EXPECT_NE(text.find("# TYPE tagfleet_query_seconds histogram\n"), std::string::npos);
  EXPECT_NE(text.find("tagfleet_query_seconds_bucket{node=\"inv-t\",le=\"+Inf\"} 5\n"),
            std::string::npos);
  EXPECT_NE(text.find("# TYPE tagfleet_tags gauge\n"), std::string::npos);
  EXPECT_NE(text.find("# TYPE tagfleet_queries_where counter\n"), std::string::npos);

  const auto ready = client.Get(std::string(telemetry::kReadyPath));
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(nlohmann::json::parse(ready->body)["state"], "RUNNING");
  (*service)->Stop();
  const auto stopping = client.Get(std::string(telemetry::kReadyPath));
  ASSERT_TRUE(stopping);
  EXPECT_EQ(stopping->status, 503);
  EXPECT_EQ(nlohmann::json::parse(stopping->body)["state"], "STOPPING");
  server.Stop();
}

}  // namespace
}  // namespace tagfleet::inventory
