// AgentLoop against an in-process fake mapper over DDS (Cyclone's local delivery path, own
// domain and partition per test): delivery, resend after a mapper restart, corrections, timeout.
#include "agents/robot/agent_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "agents/robot/dataset_source.h"
#include "transport/test_support.h"

namespace tagfleet::agent {
namespace {

using namespace std::chrono_literals;
using transport::testing::TestDomain;
using transport::testing::TestPartition;

io::Dataset SmallDataset(int odometry_samples) {
  io::Dataset d;
  d.antenna_names = {"left", "right"};
  const slam::Epc epc = *slam::Epc::Parse("300000000000000000000001");
  const slam::TagIndex tag = d.tags.Intern(epc);
  for (int i = 0; i < odometry_samples; ++i) {
    d.odometry.push_back({"r1", 0.1 * i, slam::Pose2(0.1 * i, 0, 0)});
    if (i % 4 == 1) {
      slam::Fingerprint f{{{{tag, 3}}, {}}};
      d.inquiries.push_back({"r1", 0.1 * i - 0.05, f});
    }
  }
  return d;
}

std::unique_ptr<EventSource> Source(int odometry_samples) {
  auto s = DatasetSource::Create(SmallDataset(odometry_samples), "r1", "test");
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return std::move(*s);
}

// Receives inquiries and odometry, acks the highest contiguous seq it holds.
class FakeMapper {
 public:
  explicit FakeMapper(const transport::Participant& p, std::string partition)
      : participant_(p), partition_(std::move(partition)) {
    MakeEndpoints();
  }

  // Takes what arrived and acks; returns the watermark.
  uint64_t Poll() {
    auto q = inquiries_->Take();
    for (const auto& m : *q) Receive(m.seq, true);
    auto o = odometry_->Take();
    for (const auto& m : *o) Receive(m.seq, false);
    while (held_.count(watermark_ + 1) && watermark_ < ack_limit_) ++watermark_;
    if (watermark_ != last_acked_) {
      EXPECT_TRUE(acks_->Write({"r1", incarnation_, watermark_, watermark_}).ok());
      last_acked_ = watermark_;
    }
    return watermark_;
  }

  // Forgets everything not yet acknowledged, as a crashed mapper would, and comes back with a
  // new incarnation that acknowledges what it had made durable.
  // Its readers and writers are new ones, as those of a restarted process would be.
  void Restart() {
    for (auto it = held_.upper_bound(watermark_); it != held_.end();) it = held_.erase(it);
    ++incarnation_;
    MakeEndpoints();
    EXPECT_TRUE(acks_->Write({"r1", incarnation_, watermark_, watermark_}).ok());
  }

  void PublishCorrection(double stamp, slam::Pose2 pose, uint64_t version) {
    transport::TrajectoryMsg t;
    t.robot = "r1";
    t.graph_version = version;
    t.latest_stamp_s = stamp;
    t.latest_pose = pose;
    EXPECT_TRUE(trajectories_->Write(t).ok());
  }

  // Acknowledges nothing above `seq` (a mapper that stopped syncing).
  void LimitAcks(uint64_t seq) { ack_limit_ = seq; }
  const std::map<uint64_t, bool>& held() const { return held_; }
  uint64_t duplicates() const { return duplicates_; }

 private:
  void Receive(uint64_t seq, bool inquiry) {
    if (!held_.emplace(seq, inquiry).second) ++duplicates_;
  }

  void MakeEndpoints() {
    inquiries_.reset();
    odometry_.reset();
    acks_.reset();
    trajectories_.reset();
    transport::SubscriberOptions so;
    so.partition = partition_;
    so.known_antennas = {"left", "right"};
    so.dictionary = &dictionary_;
    inquiries_.emplace(
        transport::Subscriber<transport::InquiryMsg>::Create(participant_, so).value());
    odometry_.emplace(
        transport::Subscriber<transport::OdometryMsg>::Create(participant_, so).value());
    transport::PublisherOptions po;
    po.partition = partition_;
    acks_.emplace(transport::Publisher<transport::AckMsg>::Create(participant_, po).value());
    trajectories_.emplace(
        transport::Publisher<transport::TrajectoryMsg>::Create(participant_, po).value());
  }

  const transport::Participant& participant_;
  std::string partition_;
  slam::TagDictionary dictionary_;
  std::optional<transport::Subscriber<transport::InquiryMsg>> inquiries_;
  std::optional<transport::Subscriber<transport::OdometryMsg>> odometry_;
  std::optional<transport::Publisher<transport::AckMsg>> acks_;
  std::optional<transport::Publisher<transport::TrajectoryMsg>> trajectories_;
  std::map<uint64_t, bool> held_;  // seq -> is inquiry
  uint64_t watermark_ = 0, last_acked_ = 0, incarnation_ = 0x1234;
  uint64_t duplicates_ = 0;
  uint64_t ack_limit_ = UINT64_MAX;
};

AgentOptions Options(double rate) {
  AgentOptions o;
  o.robot = "r1";
  o.rate = rate;
  o.domain = TestDomain();
  o.partition = TestPartition();
  o.timeout = 30s;
  o.status_period = 200ms;
  o.outbox.stall_timeout = 500ms;
  return o;
}

TEST(AgentLoopTest, EverythingArrivesAndIsAcknowledged) {
  auto participant = transport::Participant::Create(TestDomain());
  ASSERT_TRUE(participant.ok());
  FakeMapper mapper(*participant, TestPartition());
  auto loop = AgentLoop::Create(Options(0.0), Source(400));
  ASSERT_TRUE(loop.ok()) << loop.status().ToString();
  std::atomic<bool> stop{false};
  AgentReport report;
  std::thread agent([&] { report = (*loop)->Run(stop); });
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (mapper.Poll() < 500 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(2ms);
  }
  agent.join();
  EXPECT_EQ(report.exit, AgentExit::kAllAcknowledged) << report.message;
  EXPECT_TRUE(report.complete);
  EXPECT_EQ(report.last_seq, 500u);  // 400 odometry + 100 inquiries, one seq space
  ASSERT_EQ(mapper.held().size(), 500u);
  EXPECT_EQ(mapper.held().rbegin()->first, 500u);
  // Seq order is publish order: every inquiry right after the odometry that covers it.
  size_t inquiries = 0;
  for (const auto& [seq, inquiry] : mapper.held()) {
    if (inquiry) {
      ++inquiries;
      EXPECT_FALSE(mapper.held().at(seq - 1)) << "seq " << seq;
    }
  }
  EXPECT_EQ(inquiries, 100u);
}

TEST(AgentLoopTest, ResendsWhatARestartedMapperLost) {
  auto participant = transport::Participant::Create(TestDomain());
  ASSERT_TRUE(participant.ok());
  FakeMapper mapper(*participant, TestPartition());
  AgentOptions o = Options(50.0);  // 40 s of data in 0.8 s
  auto loop = AgentLoop::Create(o, Source(400));
  ASSERT_TRUE(loop.ok());
  std::atomic<bool> stop{false};
  AgentReport report;
  std::thread agent([&] { report = (*loop)->Run(stop); });
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  bool restarted = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const uint64_t w = mapper.Poll();
    if (!restarted && w >= 100) {
      // Hold back acks for a while, then "crash" and lose everything above the watermark.
      std::this_thread::sleep_for(100ms);
      mapper.Restart();
      restarted = true;
    }
    if (w >= 500) break;
    std::this_thread::sleep_for(2ms);
  }
  agent.join();
  EXPECT_EQ(report.exit, AgentExit::kAllAcknowledged) << report.message;
  EXPECT_EQ(mapper.held().size(), 500u);
  EXPECT_GE(report.counters.rewinds_incarnation, 1u);
}

// An agent with a spool stops with messages unacknowledged; the next run on the same spool
// resends them, skips the part of the replay the spool covers and numbers on: the mapper ends
// with seqs 1..500, the whole stream, instead of a restarted numbering it would drop as old.
TEST(AgentLoopTest, ARestartedAgentResumesFromItsSpool) {
  const std::filesystem::path spool_dir =
      std::filesystem::temp_directory_path() /
      ("tagfleet-agent-loop-spool-" + std::to_string(::getpid()));
  std::filesystem::remove_all(spool_dir);
  auto participant = transport::Participant::Create(TestDomain());
  ASSERT_TRUE(participant.ok());
  FakeMapper mapper(*participant, TestPartition());
  mapper.LimitAcks(100);
  AgentOptions o = Options(0.0);
  o.spool = SpoolOptions{spool_dir, "r1"};
  o.outbox.capacity = 200;
  {
    auto loop = AgentLoop::Create(o, Source(400));
    ASSERT_TRUE(loop.ok()) << loop.status().ToString();
    std::atomic<bool> stop{false};
    AgentReport report;
    std::thread agent([&] { report = (*loop)->Run(stop); });
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (mapper.held().size() < 300 && std::chrono::steady_clock::now() < deadline) {
      mapper.Poll();
      std::this_thread::sleep_for(2ms);
    }
    stop = true;
    agent.join();
    EXPECT_EQ(report.exit, AgentExit::kStopped);
    EXPECT_EQ(report.last_seq, 300u);  // 100 acknowledged + a full outbox of 200
    EXPECT_EQ(report.watermark, 100u);
  }
  mapper.LimitAcks(UINT64_MAX);
  auto loop = AgentLoop::Create(o, Source(400));
  ASSERT_TRUE(loop.ok()) << loop.status().ToString();
  std::atomic<bool> stop{false};
  AgentReport report;
  std::thread agent([&] { report = (*loop)->Run(stop); });
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (mapper.Poll() < 500 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(2ms);
  }
  agent.join();
  EXPECT_EQ(report.exit, AgentExit::kAllAcknowledged) << report.message;
  EXPECT_EQ(report.last_seq, 500u);
  EXPECT_EQ(report.counters.already_acknowledged, 0u);
  ASSERT_EQ(mapper.held().size(), 500u);
  EXPECT_EQ(mapper.held().rbegin()->first, 500u);
  std::filesystem::remove_all(spool_dir);
}

TEST(AgentLoopTest, LogsTheCorrectionOfTheLatestCorrectedPose) {
  auto participant = transport::Participant::Create(TestDomain());
  ASSERT_TRUE(participant.ok());
  FakeMapper mapper(*participant, TestPartition());
  AgentOptions o = Options(0.0);
  o.linger = 1500ms;
  auto loop = AgentLoop::Create(o, Source(40));
  ASSERT_TRUE(loop.ok());
  std::atomic<bool> stop{false};
  AgentReport report;
  std::thread agent([&] { report = (*loop)->Run(stop); });
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (mapper.Poll() < 50 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(2ms);
  }
  // Odometry at t=2.0 is (2.0, 0, 0); the mapper says the robot is at (2.5, -1, 0.1).
  mapper.PublishCorrection(2.0, slam::Pose2(2.5, -1.0, 0.1), 7);
  agent.join();
  EXPECT_EQ(report.exit, AgentExit::kAllAcknowledged) << report.message;
  ASSERT_TRUE(report.last_correction.has_value());
  EXPECT_EQ(report.last_correction->graph_version, 7u);
  EXPECT_NEAR(report.last_correction->dx_m, 0.5, 1e-9);
  EXPECT_NEAR(report.last_correction->dy_m, -1.0, 1e-9);
  EXPECT_NEAR(report.last_correction->dtheta_rad, 0.1, 1e-9);
}

TEST(AgentLoopTest, TimesOutWithAMessageWhenNoMapperAnswers) {
  AgentOptions o = Options(0.0);
  o.timeout = 600ms;
  auto loop = AgentLoop::Create(o, Source(10));
  ASSERT_TRUE(loop.ok());
  std::atomic<bool> stop{false};
  const AgentReport report = (*loop)->Run(stop);
  EXPECT_EQ(report.exit, AgentExit::kTimedOut);
  EXPECT_NE(report.message.find("NOT matched"), std::string::npos) << report.message;
  EXPECT_FALSE(report.complete);
}

TEST(AgentLoopTest, RejectsABadRobotId) {
  AgentOptions o = Options(1.0);
  o.robot = "bad id!";
  auto loop = AgentLoop::Create(o, Source(10));
  EXPECT_EQ(loop.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace tagfleet::agent
