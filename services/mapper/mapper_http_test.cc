#include "services/mapper/mapper_http.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "http/server.h"
#include "services/mapper/trajectory_routes.h"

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
  StatusOr<std::unique_ptr<http::Server>> server =
      StartMapperHttp(options, live, node, [](std::span<const std::string>, bool) {
        return std::optional<std::vector<transport::TrajectoryMsg>>();
      });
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

// The whole trajectories on request: 503 while the mapper starts, then the list, one robot's
// poses (after since_s), and clear errors.
TEST(MapperHttpTest, ServesWholeTrajectoriesOnRequest) {
  MapperOptions options;
  options.http_listen = "127.0.0.1:0";
  LiveMap live;
  telemetry::NodeTelemetry node("mapper", transport::NodeKind::kMapper);
  std::atomic<bool> started{false};
  transport::TrajectoryMsg r1;
  r1.robot = "r1";
  r1.graph_version = 7;
  r1.latest_stamp_s = 3.5;
  r1.latest_pose = slam::Pose2(3, 1, 0.5);
  for (int i = 0; i < 4; ++i) {
    r1.nodes.stamps_s.push_back(i);
    r1.nodes.poses.emplace_back(i, 1, 0.5);
  }
  StatusOr<std::unique_ptr<http::Server>> server =
      StartMapperHttp(options, live, node,
                      [&](std::span<const std::string> only,
                          bool with_poses) -> std::optional<std::vector<transport::TrajectoryMsg>> {
                        if (!started) return std::nullopt;
                        if (!only.empty() && only.front() != "r1")
                          return std::vector<transport::TrajectoryMsg>{};
                        transport::TrajectoryMsg t = r1;
                        if (!with_poses) t.nodes = {};
                        return std::vector<transport::TrajectoryMsg>{t};
                      });
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  httplib::Client client("127.0.0.1", (*server)->port());
  auto reply = client.Get(kTrajectoriesPath);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, 503);
  started = true;
  reply = client.Get(kTrajectoriesPath);
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->status, 200);
  nlohmann::json doc = nlohmann::json::parse(reply->body);
  ASSERT_EQ(doc["robots"].size(), 1u);
  EXPECT_EQ(doc["robots"][0]["robot"], "r1");
  EXPECT_EQ(doc["robots"][0]["latest"]["t"], 3.5);

  reply = client.Get(std::string(kTrajectoriesPath) + "/r1");
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->status, 200);
  doc = nlohmann::json::parse(reply->body);
  EXPECT_EQ(doc["graph_version"], 7);
  ASSERT_EQ(doc["poses"].size(), 4u);
  EXPECT_EQ(doc["poses"][2][1], 2.0);  // [t, x, y, theta]
  reply = client.Get(std::string(kTrajectoriesPath) + "/r1?since_s=1.5");
  ASSERT_TRUE(reply);
  doc = nlohmann::json::parse(reply->body);
  ASSERT_EQ(doc["poses"].size(), 2u);
  EXPECT_EQ(doc["poses"][0][0], 2.0);

  reply = client.Get(std::string(kTrajectoriesPath) + "/r9");
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, 404);
  reply = client.Get(std::string(kTrajectoriesPath) + "/r1?since_s=soon");
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, 400);
  reply = client.Get(std::string(kTrajectoriesPath) + "/bad%20id");
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, 400);
  (*server)->Stop();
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
