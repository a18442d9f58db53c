#include "services/mapper/live_map.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "http/server.h"
#include "services/mapper/live_map_assets.h"
#include "services/mapper/live_map_routes.h"

namespace tagfleet::mapper {
namespace {

using nlohmann::json;

transport::TagMapEntryMsg Tag(const std::string& epc, double x, double y, double var_m2,
                              uint64_t map_version = 1) {
  transport::TagMapEntryMsg e;
  e.epc = *slam::Epc::Parse(epc);
  e.x_m = x;
  e.y_m = y;
  e.cov_xx_m2 = var_m2;
  e.cov_yy_m2 = var_m2;
  e.n_reads = 3;
  e.last_robot = "r1";
  e.map_version = map_version;
  return e;
}

transport::TrajectoryMsg Straight(const std::string& robot, int nodes, double y,
                                  uint64_t version = 1) {
  transport::TrajectoryMsg t;
  t.robot = robot;
  t.graph_version = version;
  for (int i = 0; i < nodes; ++i) {
    t.nodes.stamps_s.push_back(i);
    t.nodes.poses.emplace_back(i, y, 0.0);
  }
  t.latest_stamp_s = nodes;
  t.latest_pose = slam::Pose2(nodes, y, 0.25);
  return t;
}

TEST(Ellipse95Test, AxesAreTheChiSquareQuantileTimesTheStandardDeviations) {
  const Ellipse95 e = Ellipse95Of(4.0, 0.0, 1.0);
  EXPECT_NEAR(e.major_m, std::sqrt(5.991464547107979 * 4.0), 1e-9);
  EXPECT_NEAR(e.minor_m, std::sqrt(5.991464547107979), 1e-9);
  EXPECT_NEAR(e.angle_rad, 0.0, 1e-12);
  // Correlated: the major axis along the diagonal.
  const Ellipse95 d = Ellipse95Of(2.0, 1.0, 2.0);
  EXPECT_NEAR(d.angle_rad, M_PI / 4, 1e-12);
  EXPECT_NEAR(d.major_m, std::sqrt(5.991464547107979 * 3.0), 1e-9);
  EXPECT_NEAR(d.minor_m, std::sqrt(5.991464547107979 * 1.0), 1e-9);
  // Garbage in (a NaN from outside) does not give a NaN ellipse.
  EXPECT_TRUE(std::isfinite(Ellipse95Of(NAN, 0.0, 1.0).major_m));
}

TEST(Ellipse95Test, StateClassesFollowTheMajorSemiAxis) {
  EXPECT_EQ(TagStateOf({0.5, 0.1, 0.0}), "tight");
  EXPECT_EQ(TagStateOf({0.51, 0.1, 0.0}), "medium");
  EXPECT_EQ(TagStateOf({1.5, 0.1, 0.0}), "medium");
  EXPECT_EQ(TagStateOf({7.0, 0.1, 0.0}), "loose");
}

TEST(LoopClosureSegmentsTest, PlacesTheNewestClosuresAtTheirStampsAndFlagsCrossRobotOnes) {
  const std::vector<std::string> robots = {"r1", "r2", "r3"};
  const std::vector<transport::TrajectoryMsg> trajectories = {Straight("r1", 10, 0.0),
                                                              Straight("r2", 10, 5.0)};
  std::vector<slam::LoopClosureRecord> records(4);
  records[0].query = {0, 5};
  records[0].match = {0, 1};
  records[0].query_stamp_s = 5.5;
  records[0].match_stamp_s = 1.0;
  records[1].query = {1, 3};  // r2 against r1.
  records[1].match = {0, 2};
  records[1].query_stamp_s = 3.0;
  records[1].match_stamp_s = 2.0;
  records[2].query = {2, 1};  // r3 has no trajectory here: left out.
  records[2].match = {0, 1};
  records[3].query = {1, 4};
  records[3].match = {1, 2};
  records[3].query_stamp_s = 4.0;
  records[3].match_stamp_s = 2.0;

  const auto all = LoopClosureSegments(records, robots, trajectories, 10);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].query_robot, "r1");
  EXPECT_FALSE(all[0].cross_robot());
  EXPECT_NEAR(all[0].x0_m, 5.5, 1e-9);  // Interpolated between nodes 5 and 6.
  EXPECT_NEAR(all[0].x1_m, 1.0, 1e-9);
  EXPECT_TRUE(all[1].cross_robot());
  EXPECT_NEAR(all[1].y0_m, 5.0, 1e-9);
  EXPECT_NEAR(all[1].y1_m, 0.0, 1e-9);
  EXPECT_EQ(all[2].query_robot, "r2");

  const auto newest = LoopClosureSegments(records, robots, trajectories, 2);
  ASSERT_EQ(newest.size(), 2u);
  EXPECT_TRUE(newest[0].cross_robot());
  EXPECT_EQ(newest[1].match_robot, "r2");
}

class LiveMapRoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    http::ServerOptions options;
    options.listen = {"127.0.0.1", 0};
    options.worker_threads = 2;
    server_ = std::make_unique<http::Server>(options);
    MountLiveMapRoutes(server_->routes(), live_);
    ASSERT_TRUE(server_->Start().ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
  }
  json GetJson(const std::string& path, int want_status = 200) {
    const auto res = client_->Get(path);
    EXPECT_TRUE(res);
    if (!res) return {};
    EXPECT_EQ(res->status, want_status) << path << ": " << res->body;
    if (res->body.empty()) return {};
    // Errors come with http::ReplyError's type; data with a charset, which keeps them
    // uncompressed (live_map_routes.cc).
    const std::string type = res->get_header_value("Content-Type");
    EXPECT_TRUE(type == "application/json; charset=utf-8" ||
                (res->status >= 400 && type == "application/json"))
        << type;
    return json::parse(res->body);
  }

  LiveMapOptions Options() {
    LiveMapOptions o;
    o.max_path_points = 5;
    return o;
  }
  LiveMap live_{Options()};
  std::unique_ptr<http::Server> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(LiveMapRoutesTest, ServesTheEmbeddedPageAndItsScriptUsesTheEndpoints) {
  const auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("<script src=\"live_map.js\">"), std::string::npos);
  const auto script = client_->Get("/live_map.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  for (const char* path : {kLiveStatePath, kLiveTagsPath, kLiveLayoutPath})
    EXPECT_NE(script->body.find(std::string("'") + path + "'"), std::string::npos) << path;
  // What is served is byte for byte what was embedded.
  size_t embedded = 0;
  for (const WebAsset& a : LiveMapAssets()) {
    const auto res = client_->Get(std::string(a.path));
    ASSERT_TRUE(res);
    EXPECT_EQ(res->body, a.body) << a.path;
    ++embedded;
  }
  EXPECT_GE(embedded, 2u);
}

TEST_F(LiveMapRoutesTest, StateHasRobotsWithBoundedPathsAndLoopClosures) {
  json s = GetJson("/v1/live/state");
  EXPECT_EQ(s["robots"].size(), 0u);
  EXPECT_EQ(s["epoch"], live_.epoch());

  const std::vector<transport::TrajectoryMsg> full = {Straight("r2", 20, 5.0, 3),
                                                      Straight("r1", 3, 0.0, 3)};
  live_.UpdateRobots(full);
  live_.SetLoopClosures(LoopClosureSegments(std::vector<slam::LoopClosureRecord>(1),
                                            std::vector<std::string>{"r1"}, full, 10),
                        7);
  s = GetJson("/v1/live/state");
  EXPECT_EQ(s["graph_version"], 3);
  ASSERT_EQ(s["robots"].size(), 2u);
  const json& r1 = s["robots"][0];
  EXPECT_EQ(r1["robot"], "r1");
  EXPECT_EQ(r1["path_xy_m"].size(), 6u);
  EXPECT_DOUBLE_EQ(r1["x_m"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(r1["theta_rad"].get<double>(), 0.25);
  const json& r2 = s["robots"][1];
  ASSERT_EQ(r2["path_xy_m"].size(), 10u);  // The newest 5 of 20 nodes.
  EXPECT_DOUBLE_EQ(r2["path_xy_m"][0].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(r2["path_xy_m"][9].get<double>(), 5.0);
  ASSERT_EQ(s["loop_closures"].size(), 1u);
  EXPECT_EQ(s["loop_closures"][0]["cross_robot"], false);
  EXPECT_EQ(s["loop_closures"][0]["xy_m"].size(), 4u);
  EXPECT_EQ(s["loop_closures_total"], 7);

  // A latest pose alone moves the robot but keeps its path.
  transport::TrajectoryMsg latest;
  latest.robot = "r1";
  latest.graph_version = 3;
  latest.latest_pose = slam::Pose2(3.5, 0.1, 0.0);
  live_.UpdateRobots(std::span<const transport::TrajectoryMsg>(&latest, 1));
  const json moved = GetJson("/v1/live/state");
  EXPECT_GT(moved["state_version"], s["state_version"]);
  EXPECT_DOUBLE_EQ(moved["robots"][0]["x_m"].get<double>(), 3.5);
  EXPECT_EQ(moved["robots"][0]["path_xy_m"].size(), 6u);
}

TEST_F(LiveMapRoutesTest, TagsAreSentWholeThenAsDeltasAndNotAgainWhenUnchanged) {
  json t = GetJson("/v1/live/tags");
  EXPECT_EQ(t["count"], 0);
  EXPECT_EQ(t["full"], true);
  EXPECT_EQ(t["precisions"].size(), kTagStateClasses.size());

  std::vector<transport::TagMapEntryMsg> round1 = {Tag("E20000000000000000000001", 1, 2, 0.01),
                                                   Tag("E20000000000000000000002", 3, 4, 0.1),
                                                   Tag("E20000000000000000000003", 5, 6, 1.0)};
  round1[2].state = slam::TagState::kMissing;
  live_.UpdateTags(round1);
  t = GetJson("/v1/live/tags");
  EXPECT_EQ(t["count"], 3);
  ASSERT_EQ(t["tags"].size(), 3u);
  const json& first = t["tags"][0];
  EXPECT_EQ(first["epc"], "E20000000000000000000001");
  EXPECT_DOUBLE_EQ(first["x_m"].get<double>(), 1.0);
  EXPECT_NEAR(first["ellipse95"]["major_m"].get<double>(), std::sqrt(5.991464547107979 * 0.01),
              1e-3);
  EXPECT_EQ(first["precision"], "tight");
  EXPECT_EQ(t["tags"][1]["precision"], "medium");
  EXPECT_EQ(t["tags"][2]["precision"], "loose");
  EXPECT_EQ(first["state"], "present");
  EXPECT_EQ(t["tags"][2]["state"], "missing") << "the inventory's state, beside the precision";
  const uint64_t v1 = t["version"];
  const std::string epoch = t["epoch"];

  // Unchanged: 304 for since_version and for the ETag alike.
  const std::string since = "/v1/live/tags?epoch=" + epoch + "&since_version=";
  GetJson(since + std::to_string(v1), 304);
  auto res = client_->Get("/v1/live/tags");
  ASSERT_TRUE(res);
  const std::string etag = res->get_header_value("ETag");
  EXPECT_FALSE(etag.empty());
  res = client_->Get("/v1/live/tags", {{"If-None-Match", etag}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 304);
  EXPECT_TRUE(res->body.empty());

  // One tag moves, one appears: the delta holds exactly those two.
  live_.UpdateTags(
      std::vector<transport::TagMapEntryMsg>{Tag("E20000000000000000000002", 3.5, 4, 0.1, 2),
                                             Tag("E20000000000000000000004", 7, 8, 0.1, 2)});
  t = GetJson(since + std::to_string(v1));
  EXPECT_EQ(t["full"], false);
  EXPECT_EQ(t["count"], 4);
  EXPECT_EQ(t["map_version"], 2);
  ASSERT_EQ(t["tags"].size(), 2u);
  EXPECT_EQ(t["tags"][0]["epc"], "E20000000000000000000002");
  EXPECT_DOUBLE_EQ(t["tags"][0]["x_m"].get<double>(), 3.5);
  EXPECT_EQ(t["tags"][1]["epc"], "E20000000000000000000004");

  // A version of another process, or one from the future, gets everything.
  t = GetJson("/v1/live/tags?epoch=0000000000000000&since_version=" + std::to_string(v1));
  EXPECT_EQ(t["full"], true);
  EXPECT_EQ(t["tags"].size(), 4u);
  t = GetJson(since + "999");
  EXPECT_EQ(t["full"], true);
  EXPECT_EQ(t["tags"].size(), 4u);

  for (const char* bad : {"-1", "x", "1.5", "", "99999999999999999999999"}) {
    const json e = GetJson(std::string("/v1/live/tags?since_version=") + bad, 400);
    EXPECT_EQ(e["status"], "bad_request") << bad;
  }
}

TEST_F(LiveMapRoutesTest, DataIsSentUncompressedEvenToClientsThatAcceptBrotli) {
  live_.UpdateTags(
      std::vector<transport::TagMapEntryMsg>{Tag("E20000000000000000000001", 1, 2, 0.01)});
  for (const char* path : {"/v1/live/tags", "/v1/live/state", "/v1/live/layout"}) {
    const auto res = client_->Get(path, {{"Accept-Encoding", "gzip, deflate, br"}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(res->get_header_value("Content-Encoding"), "") << path;
    EXPECT_TRUE(json::accept(res->body)) << path;
  }
}

TEST_F(LiveMapRoutesTest, LayoutHasNormalisedRectangles) {
  EXPECT_EQ(GetJson("/v1/live/layout")["rects"].size(), 0u);
  live_.SetLayout({{"rack", 4, 3, 1, 2}, {"wall", 0, 0, 10, 0.2}});
  const json l = GetJson("/v1/live/layout");
  ASSERT_EQ(l["rects"].size(), 2u);
  EXPECT_EQ(l["rects"][0]["kind"], "rack");
  EXPECT_DOUBLE_EQ(l["rects"][0]["x0_m"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(l["rects"][0]["y1_m"].get<double>(), 3.0);
  EXPECT_EQ(l["rects"][1]["kind"], "wall");
}

TEST_F(LiveMapRoutesTest, ReadersNeverSeeATornSnapshotWhileTheMapperWrites) {
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int round = 1; !stop.load(); ++round) {
      const std::vector<transport::TrajectoryMsg> t = {Straight("r1", 1 + round % 50, 0.0, round)};
      live_.UpdateRobots(t);
      live_.UpdateTags(std::vector<transport::TagMapEntryMsg>{
          Tag("E20000000000000000000001", round, 0, 0.01, round)});
    }
  });
  uint64_t last_state = 0;
  for (int i = 0; i < 200; ++i) {
    const json s = GetJson("/v1/live/state");
    const uint64_t v = s["state_version"];
    EXPECT_GE(v, last_state);
    last_state = v;
    if (!s["robots"].empty()) {
      const json& r = s["robots"][0];
      // The path ends one node before the latest pose, whatever round it is from.
      const size_t n = r["path_xy_m"].size();
      ASSERT_GE(n, 2u);
      EXPECT_DOUBLE_EQ(r["path_xy_m"][n - 2].get<double>() + 1.0, r["x_m"].get<double>());
    }
    const json t = GetJson("/v1/live/tags");
    EXPECT_LE(t["tags"].size(), 1u);
  }
  stop = true;
  writer.join();
}

}  // namespace
}  // namespace tagfleet::mapper
