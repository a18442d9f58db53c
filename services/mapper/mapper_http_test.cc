#include "services/mapper/mapper_http.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "http/server.h"

namespace tagfleet::mapper {
namespace {

namespace fs = std::filesystem;

TEST(MapperHttpTest, ServesTheLiveMapAndTheTelemetryOnAFreePortAndWritesThePortFile) {
  const fs::path dir = fs::temp_directory_path() / ("mapper_http_test." + std::to_string(getpid()));
  fs::create_directories(dir);
  MapperOptions options;
  options.http_listen = "127.0.0.1:0";
  options.http_port_file = (dir / "port").string();
  LiveMap live;
  telemetry::NodeTelemetry node("mapper", transport::NodeKind::kMapper);
  StatusOr<std::unique_ptr<http::Server>> server = StartMapperHttp(options, live, node);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  std::ifstream in(dir / "port");
  int port = 0;
  in >> port;
  EXPECT_EQ(port, (*server)->port());
  httplib::Client client("127.0.0.1", port);
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  const auto state = client.Get("/v1/live/state");
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, 200);
  // One server for both: the telemetry's routes answer on the same port.
  const auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  const auto health = client.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  (*server)->Stop();
  fs::remove_all(dir);
}

TEST(MapperHttpTest, OptionsRefuseABadAddressAndAPortFileWithoutAnAddress) {
  MapperOptions options;
  options.data_dir = "/nonexistent";
  EXPECT_TRUE(options.Validate().ok());
  options.http_listen = "localhost";
  Status s = options.Validate();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--http-listen"), std::string::npos) << s.message();
  options.http_listen.clear();
  options.http_port_file = "/tmp/port";
  s = options.Validate();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--http-port-file needs --http-listen"), std::string::npos);
}

}  // namespace
}  // namespace tagfleet::mapper
