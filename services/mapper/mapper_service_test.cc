// The mapper service in-process over loopback DDS, with a test publisher as the fleet.
#include "services/mapper/mapper_service.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "io/pose_csv.h"
#include "io/text_file.h"
#include "services/mapper/testing/fleet_client.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"
#include "transport/testing/raw_sample_writer.h"

namespace tagfleet::mapper {
namespace {

using std::chrono::milliseconds;
using testing::FleetClient;
using testing::TempDir;
using transport::RejectReason;

constexpr milliseconds kTimeout{10000};

int TestDomain() { return 1 + getpid() % 200; }

std::string TestPartition() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return "mapper-" + std::to_string(getpid()) + "-" + info->name();
}

uint64_t Rejected(const MapperServiceStats& s, RejectReason r) {
  return s.rejected[static_cast<size_t>(r)];
}

bool Eventually(const std::function<bool()>& done, milliseconds timeout = kTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

class MapperServiceTest : public ::testing::Test {
 protected:
  MapperServiceTest() : dir_("mapper-service") {
    testing::SyntheticFleetOptions o;
    o.robots = 2;
    o.duration_s = 40.0;
    fleet_ = testing::MakeSyntheticFleet(o);
    options_.data_dir = (dir_.path() / "data").string();
    options_.calibration_path = testing::WriteSyntheticCalibration(dir_.path());
    options_.dds_domain = TestDomain();
    options_.partition = TestPartition();
    options_.sync_interval_s = 0.005;
    options_.optimize_period_s = 0.050;
    options_.optimize_budget_s = 0.2;
    options_.status_period_s = 0.100;
    options_.snapshot_interval_s = 0;
    options_.limits.max_reads_per_antenna = 64;
  }

  std::unique_ptr<MapperService> StartService() {
    auto s = MapperService::Create(options_);
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    if (!s.ok()) return nullptr;
    (*s)->Start();
    return std::move(s).value();
  }

  std::unique_ptr<FleetClient> Client() {
    auto c = FleetClient::Create(options_.dds_domain, options_.partition, &fleet_.tags);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    if (!c.ok()) return nullptr;
    EXPECT_TRUE((*c)->WaitForMapper(kTimeout).ok());
    return std::move(c).value();
  }

  const testing::SyntheticRobot& robot(size_t i) const { return fleet_.robots[i]; }

  TempDir dir_;
  testing::SyntheticFleet fleet_;
  MapperOptions options_;
};

TEST_F(MapperServiceTest, SitePlanNeedsAStartPoseAndAReadablePlan) {
  const std::filesystem::path plan = dir_.path() / "layout.csv";
  ASSERT_TRUE(io::WriteTextFileAtomically(plan, "kind,x0,y0,x1,y1\nshelf,0,0,1,oops\n").ok());
  options_.site_plan = plan.string();
  auto no_start = MapperService::Create(options_);
  ASSERT_FALSE(no_start.ok());
  EXPECT_NE(no_start.status().message().find("--start-pose"), std::string::npos)
      << no_start.status().ToString();

  options_.config.start_poses = {{"r1", slam::Pose2(1.0, 2.0, 0.0)}};
  options_.data_dir = (dir_.path() / "data2").string();
  auto bad_plan = MapperService::Create(options_);
  ASSERT_FALSE(bad_plan.ok());
  EXPECT_NE(bad_plan.status().ToString().find("layout.csv:2"), std::string::npos)
      << bad_plan.status().ToString();
}

TEST_F(MapperServiceTest, AcksFollowSyncDuplicatesAreIgnoredTopicsAreReordered) {
  auto service = StartService();
  ASSERT_NE(service, nullptr);
  auto client = Client();
  ASSERT_NE(client, nullptr);
  const auto& r = robot(0);
  const size_t n = 60;  // 30 steps: odometry + inquiry each.
  // Every inquiry of the batch before its odometry: the mapper must hold them until the gaps
  // (odometry seqs) fill.
  for (size_t i = 0; i < n; ++i) {
    if (r.messages[i].is_inquiry()) {
      ASSERT_TRUE(client->Publish(r.messages[i]).ok());
    }
  }
  ASSERT_TRUE(Eventually([&] { return service->Stats().held_now == n / 2; }))
      << "the inquiries wait for the odometry before them";
  for (size_t i = 0; i < n; ++i) {
    if (!r.messages[i].is_inquiry()) {
      ASSERT_TRUE(client->Publish(r.messages[i]).ok());
    }
  }
  ASSERT_TRUE(client->WaitForAck(r.name, n, service->incarnation(), kTimeout));
  EXPECT_EQ(client->ack(r.name)->watermark, n);
  // The ack is never ahead of what the store made durable.
  EXPECT_LE(client->ack(r.name)->watermark, service->core().DurableWatermark(r.name));

  // A resend of all of it: ignored, counted, nothing changes.
  for (size_t i = 0; i < n; ++i) ASSERT_TRUE(client->Publish(r.messages[i]).ok());
  ASSERT_TRUE(Eventually([&] { return service->Stats().ingest.duplicates >= n; }));
  const MapperServiceStats s = service->Stats();
  EXPECT_EQ(s.ingest.duplicates, n);
  EXPECT_EQ(s.passed_backwards, n) << "resends below the topic's last seq reach the mapper";
  EXPECT_EQ(s.core.inquiries_applied, n / 2);
  EXPECT_EQ(s.core.odometry_applied, n / 2);
  EXPECT_EQ(s.core.nodes, n / 2);
  EXPECT_EQ(s.ingest.reordered, n / 2) << "every inquiry waited for its odometry";
  EXPECT_EQ(s.ingest.held, n / 2);
  EXPECT_EQ(s.rejected_total, 0u);
  EXPECT_GT(s.status_published, 0u);
  ASSERT_TRUE(service->Stop(/*final_outputs=*/true).ok());
  auto csv = io::ReadPoseCsvFile(dir_.path() / "data" / "estimated.csv");
  ASSERT_TRUE(csv.ok()) << csv.status().ToString();
  EXPECT_EQ(csv->size(), n / 2);
}

TEST_F(MapperServiceTest, CorrectedTrajectoriesArePublished) {
  options_.trajectory_nodes = 5;  // A window far shorter than the run.
  auto service = StartService();
  ASSERT_NE(service, nullptr);
  auto client = Client();
  ASSERT_NE(client, nullptr);
  // Both robots, in stamp order, until cross-robot closures joined them.
  std::vector<const RobotMessage*> order;
  for (const auto& r : fleet_.robots)
    for (const auto& m : r.messages) order.push_back(&m);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) {
    return a->stamp_s() < b->stamp_s() ||
           (a->stamp_s() == b->stamp_s() && !a->is_inquiry() && b->is_inquiry());
  });
  for (const RobotMessage* m : order) ASSERT_TRUE(client->Publish(*m).ok());
  for (const auto& r : fleet_.robots)
    ASSERT_TRUE(client->WaitForAck(r.name, r.messages.size(), service->incarnation(), kTimeout));
  ASSERT_TRUE(Eventually([&] {
    client->Poll();
    const auto& t = client->trajectories();
    return t.size() == 2 && t.at("r1").graph_version >= 1 && t.at("r2").graph_version >= 1 &&
           !t.at("r1").nodes.empty();
  })) << "both robots in the map frame with corrected trajectories";
  {
    // A round's sample is the newest window, with the older poses counted, not sent.
    const transport::TrajectoryMsg& r1 = client->trajectories().at("r1");
    EXPECT_EQ(r1.nodes.size(), 5u);
    EXPECT_GT(r1.omitted_nodes, 0u);
    EXPECT_LE(r1.omitted_nodes + r1.nodes.size(), robot(0).truth.size());
  }
  // Detection waits for idle time on the ingest thread, which the end of input leaves.
  ASSERT_TRUE(Eventually([&] { return service->Stats().core.pending_detections == 0; }));
  const MapperServiceStats s = service->Stats();
  EXPECT_EQ(s.core.frames, 1u);
  EXPECT_GT(s.core.loop_closures, 0u);
  EXPECT_GE(s.optimizer.rounds, 1u);
  // The latest pose belongs to the newest data.
  ASSERT_TRUE(Eventually([&] {
    client->Poll();
    return client->trajectories().at("r2").latest_stamp_s == robot(1).truth.back().stamp_s;
  }));
  ASSERT_TRUE(service->Stop(true).ok());
}

TEST_F(MapperServiceTest, BadSamplesAreRejectedAndCountedWhileAGoodRobotIsServed) {
  auto service = StartService();
  ASSERT_NE(service, nullptr);
  auto client = Client();
  ASSERT_NE(client, nullptr);
  using transport::testing::RawInquiry;
  using transport::testing::RawOdometry;
  auto raw =
      transport::testing::RawSampleWriter::Create(client->participant(), options_.partition, "bad");
  ASSERT_TRUE(raw.ok()) << raw.status().ToString();
  ASSERT_TRUE((*raw)->WaitForReaders(1, kTimeout).ok());
  auto odo = [&](const char* robot, uint64_t seq, double stamp, double x) {
    ASSERT_TRUE((*raw)->Write(RawOdometry{robot, seq, stamp, x}).ok());
  };
  auto inq = [&](const RawInquiry& r) { ASSERT_TRUE((*raw)->Write(r).ok()); };
  const double nan = std::numeric_limits<double>::quiet_NaN();

  const auto& good = robot(0);
  const size_t half = good.messages.size() / 2;
  for (size_t i = 0; i < half; ++i) ASSERT_TRUE(client->Publish(good.messages[i]).ok());
  // The bad robot's stream: two good messages, then garbage of every kind.
  odo("bad", 1, 1.0, 0.0);
  inq({"bad", 2, 1.0, "left", 3, 3, {}});
  // Stored before the garbage (the two topics are not ordered with respect to each other).
  ASSERT_TRUE(client->WaitForAck("bad", 2, service->incarnation(), kTimeout));
  odo("bad", 3, 2.0, nan);                  // NaN pose
  odo("bad", 3, 2.0, 1e9);                  // off the map
  odo("bad robot", 3, 2.0, 0.0);            // bad robot id
  odo("bad", 0, 2.0, 0.0);                  // seq 0
  inq({"bad", 3, 2.0, "left", 65, 3, {}});  // oversized list (receiver limit 64)
  inq({"bad", 3, 2.0, "mast", 3, 3, {}});   // unknown antenna
  inq({"bad", 3, 2.0, "left", 3, 0, {}});   // zero count
  inq({"bad", 3, 2.0, "left", 1, 3, "3034F87DE4000000000000ZZ"});  // malformed EPC
  odo("bad", 2, 1.0, 0.0);                    // seq backwards: a resend of a stored seq
  odo("bad", 5, 0.5, 0.0);                    // stamp backwards
  odo(good.name.c_str(), 1000, 1000.0, 0.0);  // robot "bad" writing as the good robot
  for (size_t i = half; i < good.messages.size(); ++i)
    ASSERT_TRUE(client->Publish(good.messages[i]).ok());

  ASSERT_TRUE(client->WaitForAck(good.name, good.messages.size(), service->incarnation(), kTimeout))
      << "the good robot is served to the end";
  ASSERT_TRUE(client->WaitForAck("bad", 2, service->incarnation(), kTimeout));
  ASSERT_TRUE(Eventually([&] { return service->Stats().rejected_total >= 10; }));
  const MapperServiceStats s = service->Stats();
  EXPECT_EQ(Rejected(s, RejectReason::kNonFinite), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kOutOfRange), 2u);  // |x| > 1e6 m, seq 0
  EXPECT_EQ(Rejected(s, RejectReason::kBadId), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kOversizedList), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kUnknownAntenna), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kBadCount), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kMalformedEpc), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kStampBackwards), 1u);
  EXPECT_EQ(Rejected(s, RejectReason::kRobotMismatch), 1u);
  EXPECT_EQ(s.rejected_total, 10u);
  EXPECT_EQ(s.ingest.duplicates, 1u) << "the backwards seq is a resend of a stored message";
  EXPECT_EQ(client->ack("bad")->watermark, 2u);
  EXPECT_EQ(s.core.inquiries_applied, good.inquiries + 1);
  EXPECT_EQ(s.core.pipeline_errors, 0u);
  ASSERT_TRUE(service->Stop(false).ok());
}

// The per-robot budgets (robot_limits.h): a robot flooding new EPCs or inquiries is refused
// and counted; the robot next to it is served to the end.
TEST_F(MapperServiceTest, ARobotOverItsBudgetsIsRefusedAndAnotherIsServed) {
  const auto& good = robot(0);
  options_.robot_limits.new_tags_per_s = 1e-6;  // No refill within the test.
  options_.robot_limits.new_tags_burst = static_cast<double>(fleet_.tags.size()) + 100.0;
  options_.robot_limits.inquiries_per_s = 1e-6;
  options_.robot_limits.inquiry_burst = static_cast<double>(good.inquiries) + 20.0;
  auto service = StartService();
  ASSERT_NE(service, nullptr);
  auto client = Client();
  ASSERT_NE(client, nullptr);
  auto tags_flood = transport::testing::RawSampleWriter::Create(client->participant(),
                                                                options_.partition, "tags");
  ASSERT_TRUE(tags_flood.ok()) << tags_flood.status().ToString();
  auto rate_flood = transport::testing::RawSampleWriter::Create(client->participant(),
                                                                options_.partition, "chatty");
  ASSERT_TRUE(rate_flood.ok()) << rate_flood.status().ToString();
  ASSERT_TRUE((*tags_flood)->WaitForReaders(1, kTimeout).ok());
  ASSERT_TRUE((*rate_flood)->WaitForReaders(1, kTimeout).ok());

  const size_t half = good.messages.size() / 2;
  for (size_t i = 0; i < half; ++i) ASSERT_TRUE(client->Publish(good.messages[i]).ok());
  // 60 fresh EPCs each: the burst takes (tags + 100) / 60 inquiries at most, then every later
  // one is refused. EPC numbers from 1e6 on are not among the synthetic fleet's tags.
  const size_t burst_inquiries = static_cast<size_t>(options_.robot_limits.new_tags_burst) / 60 + 1;
  const size_t tag_inquiries = burst_inquiries + 10;
  for (size_t k = 0; k < tag_inquiries; ++k) {
    transport::testing::RawInquiry q{"tags", k + 1, static_cast<double>(k), "left", 60, 3, {}};
    q.first_epc = 1000000 + static_cast<uint32_t>(60 * k);
    ASSERT_TRUE((*tags_flood)->Write(q).ok());
  }
  // One known EPC each, more inquiries than the burst.
  const size_t chatty_inquiries = good.inquiries + 40;
  for (size_t k = 0; k < chatty_inquiries; ++k) {
    ASSERT_TRUE((*rate_flood)
                    ->Write(transport::testing::RawInquiry{
                        "chatty", k + 1, static_cast<double>(k), "left", 1, 3, {}})
                    .ok());
  }
  for (size_t i = half; i < good.messages.size(); ++i)
    ASSERT_TRUE(client->Publish(good.messages[i]).ok());

  ASSERT_TRUE(client->WaitForAck(good.name, good.messages.size(), service->incarnation(), kTimeout))
      << "the robot within its budgets is served to the end";
  ASSERT_TRUE(Eventually([&] {
    const MapperServiceStats s = service->Stats();
    return s.limits.limited_inquiry_rate >= chatty_inquiries - good.inquiries - 20 &&
           s.limits.limited_new_tags >= tag_inquiries - burst_inquiries;
  })) << service->Stats().limits.limited_new_tags
      << " " << service->Stats().limits.limited_inquiry_rate;
  const MapperServiceStats s = service->Stats();
  EXPECT_EQ(s.limits.limited_inquiry_rate, chatty_inquiries - good.inquiries - 20);
  EXPECT_GE(s.limits.limited_new_tags, tag_inquiries - burst_inquiries);
  EXPECT_EQ(Rejected(s, RejectReason::kOverLimit),
            s.limits.limited_inquiry_rate + s.limits.limited_new_tags);
  // What the budgets let through was applied in seq order; the refused seqs leave a gap that an
  // agent would fill by resending.
  ASSERT_TRUE(client->WaitForAck("chatty", good.inquiries + 20, service->incarnation(), kTimeout));
  EXPECT_EQ(client->ack("chatty")->watermark, good.inquiries + 20);
  ASSERT_TRUE(client->WaitForAck("tags", burst_inquiries - 1, service->incarnation(), kTimeout));
  EXPECT_LE(client->ack("tags")->watermark, burst_inquiries);
  EXPECT_GE(client->ack("tags")->watermark, burst_inquiries - 1);
  // The fleet's own tags, the EPCs of the admitted flood inquiries and chatty's one: none of the
  // refused inquiries' EPCs reached the store's dictionary.
  EXPECT_LE(service->Stats().store.tags,
            fleet_.tags.size() + 60 * client->ack("tags")->watermark + 1);
  ASSERT_TRUE(service->Stop(false).ok());
}

TEST_F(MapperServiceTest, RestartKeepsEverythingAckedAndContinues) {
  const auto& r = robot(0);
  const size_t half = r.messages.size() / 2;
  uint64_t first_incarnation = 0;
  uint64_t acked = 0;
  {
    auto service = StartService();
    ASSERT_NE(service, nullptr);
    first_incarnation = service->incarnation();
    auto client = Client();
    for (size_t i = 0; i < half; ++i) ASSERT_TRUE(client->Publish(r.messages[i]).ok());
    ASSERT_TRUE(client->WaitForAck(r.name, half, first_incarnation, kTimeout));
    acked = client->ack(r.name)->watermark;
    // Destroyed without Stop: no final optimisation, no estimated.csv.
  }
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "data" / "estimated.csv"));
  options_.calibration_path.clear();  // A restart takes the copy in DATA.
  auto service = StartService();
  ASSERT_NE(service, nullptr);
  EXPECT_NE(service->incarnation(), first_incarnation);
  auto client = Client();
  // The new incarnation's ack says where to continue: nothing acknowledged was lost.
  ASSERT_TRUE(client->WaitForAck(r.name, acked, service->incarnation(), kTimeout));
  const uint64_t w = client->ack(r.name)->watermark;
  EXPECT_GE(w, acked);
  // The agent resends from a little before the watermark (duplicates are harmless) to the end.
  for (size_t i = w > 10 ? w - 10 : 0; i < r.messages.size(); ++i)
    ASSERT_TRUE(client->Publish(r.messages[i]).ok());
  ASSERT_TRUE(client->WaitForAck(r.name, r.messages.size(), service->incarnation(), kTimeout));
  const MapperServiceStats s = service->Stats();
  EXPECT_EQ(s.core.nodes, r.inquiries) << "every inquiry exactly once";
  EXPECT_EQ(s.ingest.duplicates, std::min<uint64_t>(w, 10));
  ASSERT_TRUE(service->Stop(true).ok());
  auto csv = io::ReadPoseCsvFile(dir_.path() / "data" / "estimated.csv");
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(csv->size(), r.inquiries);
}

}  // namespace
}  // namespace tagfleet::mapper
