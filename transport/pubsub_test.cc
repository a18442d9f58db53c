// Publishers and subscribers of every topic, in one process over loopback.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "transport/codecs.h"
#include "transport/publisher.h"
#include "transport/robot_partition.h"
#include "transport/subscriber.h"
#include "transport/test_support.h"
#include "transport/typed_reader.h"
#include "transport/typed_writer.h"
#include "transport/waitset.h"

namespace tagfleet::transport {
namespace {

using std::chrono::milliseconds;
using testing::Eventually;
using testing::MakeParticipant;
using testing::TakeAtLeast;
using testing::TakeUntilHandled;
using testing::TestPartition;

constexpr milliseconds kMatchTimeout{5000};
constexpr const char* kEpcA = "3034F87DE40000000000000A";
constexpr const char* kEpcB = "3034F87DE40000000000000B";

slam::Epc E(const char* hex) { return *slam::Epc::Parse(hex); }

// Keeps allocations made in its scope out of LeakSanitizer's report (no-op without ASan).
struct ScopedLeakCheckOff {
#if defined(__SANITIZE_ADDRESS__)
  ScopedLeakCheckOff() { __lsan_disable(); }
  ~ScopedLeakCheckOff() { __lsan_enable(); }
#endif
};

// Two participants, as two processes would have; the same partition, as one deployment would.
class PubSubTest : public ::testing::Test {
 protected:
  PubSubTest() : pub_participant_(MakeParticipant()), sub_participant_(MakeParticipant()) {}

  // Inquiry and odometry publishers speak for "robot-1" unless options.robot says otherwise.
  template <typename Msg>
  Publisher<Msg> MakePublisher(PublisherOptions options = {}) {
    options.partition = TestPartition();
    if (Codec<Msg>::kRobotBound && options.robot.empty()) options.robot = "robot-1";
    StatusOr<Publisher<Msg>> p = Publisher<Msg>::Create(pub_participant_, std::move(options));
    EXPECT_TRUE(p.ok()) << p.status().ToString();
    return std::move(*p);
  }

  template <typename Msg>
  Status MakePublisherStatus(PublisherOptions options) {
    options.partition = TestPartition();
    return Publisher<Msg>::Create(pub_participant_, std::move(options)).status();
  }

  template <typename Msg>
  Subscriber<Msg> MakeSubscriber(SubscriberOptions options = {}) {
    options.partition = TestPartition();
    StatusOr<Subscriber<Msg>> s = Subscriber<Msg>::Create(sub_participant_, std::move(options));
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    return std::move(*s);
  }

  // A writer of raw wire samples, to send what a well-behaved publisher refuses to; for
  // inquiries and odometry in the partition of robot `bound_to`.
  template <typename Msg>
  TypedWriter<typename Codec<Msg>::Wire> MakeRawWriter(const std::string& bound_to = "robot-1") {
    using C = Codec<Msg>;
    const std::string partition =
        C::kRobotBound ? RobotPartition(TestPartition(), bound_to) : TestPartition();
    auto w = TypedWriter<typename C::Wire>::Create(pub_participant_, C::Descriptor(), C::kTopic,
                                                   C::Qos(), partition);
    EXPECT_TRUE(w.ok()) << w.status().ToString();
    return std::move(*w);
  }

  template <typename Msg>
  Msg RoundTrip(const Msg& msg, PublisherOptions pub_options = {},
                SubscriberOptions sub_options = {}) {
    Publisher<Msg> pub = MakePublisher<Msg>(std::move(pub_options));
    Subscriber<Msg> sub = MakeSubscriber<Msg>(std::move(sub_options));
    EXPECT_TRUE(pub.WaitForSubscribers(1, kMatchTimeout).ok());
    EXPECT_TRUE(sub.WaitForPublishers(1, kMatchTimeout).ok());
    const Status written = pub.Write(msg);
    EXPECT_TRUE(written.ok()) << written.ToString();
    std::vector<Msg> got = TakeAtLeast(sub, 1);
    EXPECT_EQ(got.size(), 1u);
    EXPECT_EQ(sub.rejects().total(), 0u);
    return got.empty() ? Msg{} : std::move(got.front());
  }

  Participant pub_participant_;
  Participant sub_participant_;
};

TEST_F(PubSubTest, InquiryRoundTrip) {
  slam::TagDictionary sender;
  const slam::TagIndex a = sender.Intern(E(kEpcA));
  const slam::TagIndex b = sender.Intern(E(kEpcB));
  InquiryMsg msg;
  msg.seq = 1;
  msg.antenna_names = {"left", "right"};
  msg.inquiry.robot = "robot-1";
  msg.inquiry.stamp_s = 2.5;
  msg.inquiry.fingerprint.antennas = {{{a, 4}, {b, 1}}, {}};

  slam::TagDictionary receiver;
  SubscriberOptions sub_options;
  sub_options.known_antennas = {"left", "right"};
  sub_options.dictionary = &receiver;
  PublisherOptions pub_options;
  pub_options.dictionary = &sender;
  const InquiryMsg got = RoundTrip(msg, pub_options, sub_options);
  // Both dictionaries interned A then B, so indices agree and the messages compare equal.
  EXPECT_EQ(got, msg);
  EXPECT_EQ(receiver.size(), 2u);
}

TEST_F(PubSubTest, OdometryRoundTrip) {
  const OdometryMsg msg{"robot-1", 7, 3.25, slam::Pose2(1.5, -2.5, 0.75)};
  const OdometryMsg got = RoundTrip(msg);
  EXPECT_EQ(got.robot, msg.robot);
  EXPECT_EQ(got.seq, msg.seq);
  EXPECT_EQ(got.stamp_s, msg.stamp_s);
  EXPECT_TRUE(slam::ApproxEqual(got.pose, msg.pose, 0.0, 0.0));
}

TEST_F(PubSubTest, AckRoundTrip) {
  const AckMsg msg{"robot-1", 0x1234, 10, 20};
  EXPECT_EQ(RoundTrip(msg), msg);
}

TEST_F(PubSubTest, TrajectoryRoundTripWithManyNodes) {
  TrajectoryMsg msg;
  msg.robot = "robot-1";
  msg.graph_version = 3;
  // 20000 nodes (640 kB) travel as many fragments.
  for (int i = 0; i < 20000; ++i) {
    msg.nodes.stamps_s.push_back(0.5 * i);
    msg.nodes.poses.emplace_back(0.01 * i, std::sin(0.001 * i), 0.0001 * i);
  }
  msg.latest_stamp_s = msg.nodes.stamps_s.back() + 0.2;
  msg.latest_pose = slam::Pose2(1, 2, 3);
  const TrajectoryMsg got = RoundTrip(msg);
  EXPECT_EQ(got.robot, msg.robot);
  EXPECT_EQ(got.graph_version, 3u);
  EXPECT_EQ(got.latest_stamp_s, msg.latest_stamp_s);
  ASSERT_EQ(got.nodes.size(), msg.nodes.size());
  EXPECT_EQ(got.nodes.stamps_s, msg.nodes.stamps_s);
  EXPECT_EQ(got.nodes.poses.back().y_m, msg.nodes.poses.back().y_m);
}

TEST_F(PubSubTest, TagMapEntryRoundTrip) {
  TagMapEntryMsg msg;
  msg.epc = E(kEpcA);
  msg.x_m = 4;
  msg.y_m = 5;
  msg.cov_xx_m2 = 0.1;
  msg.cov_yy_m2 = 0.2;
  msg.n_reads = 9;
  msg.last_seen_s = 100;
  msg.last_robot = "robot-2";
  msg.map_version = 4;
  EXPECT_EQ(RoundTrip(msg), msg);
  msg.state = slam::TagState::kUnplaced;
  EXPECT_EQ(RoundTrip(msg), msg);
}

// Cyclone will not serialize an enum value outside the type (docs/wire-protocol.md,
// "Validation"), so an unknown state fails at the writer; CheckTagMapEntry is the defence behind
// it (validation_test.cc).
TEST_F(PubSubTest, TagMapEntryWithAnUnknownStateIsRefusedBeforeTheWire) {
  auto raw = MakeRawWriter<TagMapEntryMsg>();
  Subscriber<TagMapEntryMsg> sub = MakeSubscriber<TagMapEntryMsg>();
  ASSERT_TRUE(raw.WaitForReaders(1, kMatchTimeout).ok());
  tagfleet_wire_TagMapEntry s{};
  std::snprintf(s.epc, sizeof s.epc, "%s", kEpcA);
  s.n_reads = 1;
  std::snprintf(s.last_robot, sizeof s.last_robot, "%s", "r1");
  const int32_t bogus = 7;
  std::memcpy(&s.state, &bogus, sizeof(bogus));
  EXPECT_EQ(raw.Write(s).code(), StatusCode::kInvalidArgument);
  s.state = tagfleet_wire_TAG_UNPLACED;
  ASSERT_TRUE(raw.Write(s).ok());
  std::vector<TagMapEntryMsg> got = TakeUntilHandled(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].state, slam::TagState::kUnplaced);
  EXPECT_EQ(sub.rejects().total(), 0u);
}

TEST_F(PubSubTest, InventoryRequestRoundTrip) {
  InventoryRequestMsg msg;
  msg.client_id = "client-1";
  msg.request_id = 77;
  msg.kind = QueryKind::kNear;
  msg.x_m = 1;
  msg.y_m = 2;
  msg.radius_m = 3;
  msg.limit = 20;
  EXPECT_EQ(RoundTrip(msg), msg);
  msg.state_mask = slam::TagStateBit(slam::TagState::kUnplaced);
  EXPECT_EQ(RoundTrip(msg), msg);
}

TEST_F(PubSubTest, InventoryReplyRoundTrip) {
  InventoryReplyMsg msg;
  msg.client_id = "client-1";
  msg.request_id = 77;
  msg.status = ReplyStatus::kOk;
  msg.map_version = 4;
  TagMapEntryMsg entry;
  entry.epc = E(kEpcB);
  entry.n_reads = 1;
  entry.last_robot = "r";
  msg.results = {entry, entry};
  msg.results[1].epc = E(kEpcA);
  EXPECT_EQ(RoundTrip(msg), msg);
}

TEST_F(PubSubTest, StatusRoundTrip) {
  StatusMsg msg;
  msg.node = "inventory-1";
  msg.kind = NodeKind::kInventory;
  msg.state = NodeState::kRunning;
  msg.stamp_s = 12;
  msg.detail = "serving";
  msg.counters = {{"queries", 5}};
  EXPECT_EQ(RoundTrip(msg), msg);
}

TEST_F(PubSubTest, LateJoinerGetsOnlyTheLatestAckPerRobot) {
  Publisher<AckMsg> pub = MakePublisher<AckMsg>();
  ASSERT_TRUE(pub.Write(AckMsg{"robot-1", 9, 1, 1}).ok());
  ASSERT_TRUE(pub.Write(AckMsg{"robot-1", 9, 5, 8}).ok());
  ASSERT_TRUE(pub.Write(AckMsg{"robot-2", 9, 3, 0}).ok());
  // The subscriber exists only after every write.
  Subscriber<AckMsg> sub = MakeSubscriber<AckMsg>();
  std::vector<AckMsg> got = TakeAtLeast(sub, 2);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end(),
            [](const AckMsg& x, const AckMsg& y) { return x.robot < y.robot; });
  EXPECT_EQ(got[0], (AckMsg{"robot-1", 9, 5, 8}));
  EXPECT_EQ(got[1], (AckMsg{"robot-2", 9, 3, 0}));
  StatusOr<bool> more = sub.WaitForData(milliseconds(100));
  ASSERT_TRUE(more.ok());
  EXPECT_FALSE(*more);
}

TEST_F(PubSubTest, VolatileTopicDoesNotReplayToLateJoiner) {
  Publisher<OdometryMsg> pub = MakePublisher<OdometryMsg>();
  ASSERT_TRUE(pub.Write(OdometryMsg{"robot-1", 1, 0.0, {}}).ok());
  Subscriber<OdometryMsg> sub = MakeSubscriber<OdometryMsg>();
  ASSERT_TRUE(pub.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(pub.Write(OdometryMsg{"robot-1", 2, 1.0, {}}).ok());
  std::vector<OdometryMsg> got = TakeAtLeast(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 2u);
}

TEST_F(PubSubTest, PublisherRefusesWhatReceiversWouldDrop) {
  Publisher<OdometryMsg> pub = MakePublisher<OdometryMsg>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pub.Write(OdometryMsg{"robot-1", 1, 0.0, slam::Pose2(nan, 0, 0)}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(pub.Write(OdometryMsg{"robot 1", 1, 0.0, {}}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(pub.Write(OdometryMsg{std::string(65, 'r'), 1, 0.0, {}}).code(),
            StatusCode::kInvalidArgument);
  StatusOr<Publisher<InquiryMsg>> no_dictionary =
      Publisher<InquiryMsg>::Create(pub_participant_, {});
  EXPECT_EQ(no_dictionary.status().code(), StatusCode::kInvalidArgument);
  StatusOr<Subscriber<InquiryMsg>> no_antennas =
      Subscriber<InquiryMsg>::Create(sub_participant_, {});
  EXPECT_EQ(no_antennas.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(PubSubTest, BadOdometryIsDroppedAndCountedPerReason) {
  auto raw = MakeRawWriter<OdometryMsg>("r1");
  Subscriber<OdometryMsg> sub = MakeSubscriber<OdometryMsg>();
  ASSERT_TRUE(raw.WaitForReaders(1, kMatchTimeout).ok());
  auto sample = [](const char* robot, uint64_t seq, double stamp_s, double x_m) {
    tagfleet_wire_Odometry s{};
    std::snprintf(s.robot, sizeof s.robot, "%s", robot);
    s.seq = seq;
    s.stamp_s = stamp_s;
    s.x_m = x_m;
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(raw.Write(sample("r1", 5, 5.0, 0.0)).ok());   // accepted
  ASSERT_TRUE(raw.Write(sample("r1", 6, 6.0, nan)).ok());   // NaN pose
  ASSERT_TRUE(raw.Write(sample("r 1", 6, 6.0, 0.0)).ok());  // bad robot id
  ASSERT_TRUE(raw.Write(sample("r1", 5, 6.0, 0.0)).ok());   // duplicate seq (resend)
  ASSERT_TRUE(raw.Write(sample("r1", 4, 6.0, 0.0)).ok());   // seq backwards
  ASSERT_TRUE(raw.Write(sample("r1", 7, 4.0, 0.0)).ok());   // stamp backwards
  ASSERT_TRUE(raw.Write(sample("r1", 8, 8.0, 1.0)).ok());   // accepted
  std::vector<OdometryMsg> got = TakeUntilHandled(sub, 7);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].seq, 5u);
  EXPECT_EQ(got[1].seq, 8u);
  EXPECT_EQ(sub.accepted(), 2u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kNonFinite), 1u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kBadId), 1u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kStaleSeq), 2u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kStampBackwards), 1u);
  EXPECT_EQ(sub.rejects().total(), 5u);
}

TEST_F(PubSubTest, ARobotsPublisherWritesOnlyAsThatRobot) {
  Publisher<OdometryMsg> pub = MakePublisher<OdometryMsg>();
  const Status other = pub.Write(OdometryMsg{"robot-2", 1, 0.0, {}});
  EXPECT_EQ(other.code(), StatusCode::kInvalidArgument) << other.ToString();
  PublisherOptions nobody;
  nobody.partition = TestPartition();
  EXPECT_EQ(Publisher<OdometryMsg>::Create(pub_participant_, nobody).status().code(),
            StatusCode::kInvalidArgument)
      << "an odometry publisher needs the robot it speaks for";
  nobody.robot = "robot 1";
  EXPECT_EQ(Publisher<OdometryMsg>::Create(pub_participant_, nobody).status().code(),
            StatusCode::kInvalidArgument);
}

// What DDS Security's permissions make binding (docs/security.md): a writer in robot r1's
// partition speaks for r1 only, and a writer outside every robot partition for nobody.
TEST_F(PubSubTest, ASampleFromAnotherRobotsPartitionIsRefusedAndCounted) {
  auto r1 = MakeRawWriter<OdometryMsg>("r1");
  using C = Codec<OdometryMsg>;
  auto unbound = TypedWriter<C::Wire>::Create(pub_participant_, C::Descriptor(), C::kTopic,
                                              C::Qos(), TestPartition());
  ASSERT_TRUE(unbound.ok());
  Subscriber<OdometryMsg> sub = MakeSubscriber<OdometryMsg>();
  ASSERT_TRUE(r1.WaitForReaders(1, kMatchTimeout).ok());
  auto sample = [](const char* robot, uint64_t seq) {
    tagfleet_wire_Odometry s{};
    std::snprintf(s.robot, sizeof s.robot, "%s", robot);
    s.seq = seq;
    s.stamp_s = static_cast<double>(seq);
    return s;
  };
  ASSERT_TRUE(r1.Write(sample("r1", 1)).ok());  // accepted
  ASSERT_TRUE(r1.Write(sample("r2", 1)).ok());  // r1 writing as r2
  ASSERT_TRUE(r1.Write(sample("r1", 2)).ok());  // accepted
  std::vector<OdometryMsg> got = TakeUntilHandled(sub, 3);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].robot, "r1");
  EXPECT_EQ(got[1].robot, "r1");
  EXPECT_EQ(sub.rejects().count(RejectReason::kRobotMismatch), 1u);
  // The base partition is not a robot's: the reader does not even match it.
  EXPECT_EQ(*unbound->MatchedReaders(), 0u);
}

StatusMsg Heartbeat(const std::string& node, NodeKind kind) {
  StatusMsg msg;
  msg.node = node;
  msg.kind = kind;
  msg.state = NodeState::kRunning;
  msg.stamp_s = 1;
  return msg;
}

// An agent's heartbeats are bound to its robot as its data are (docs/security.md, "Identity and
// robot id"): its publisher writes in the robot's partition, a service's in the plain one, and
// one status reader takes both.
TEST_F(PubSubTest, AnAgentsHeartbeatTravelsInItsRobotsPartition) {
  PublisherOptions agent_options;
  agent_options.robot = "r1";
  Publisher<StatusMsg> agent = MakePublisher<StatusMsg>(agent_options);
  Publisher<StatusMsg> mapper = MakePublisher<StatusMsg>();
  Subscriber<StatusMsg> sub = MakeSubscriber<StatusMsg>();
  ASSERT_TRUE(agent.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(mapper.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_EQ(AgentNodeName("r1"), "agent-r1");
  ASSERT_TRUE(agent.Write(Heartbeat("agent-r1", NodeKind::kAgent)).ok());
  ASSERT_TRUE(mapper.Write(Heartbeat("mapper", NodeKind::kMapper)).ok());
  std::vector<StatusMsg> got = TakeAtLeast(sub, 2);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end(),
            [](const StatusMsg& x, const StatusMsg& y) { return x.node < y.node; });
  EXPECT_EQ(got[0].node, "agent-r1");
  EXPECT_EQ(got[1].node, "mapper");
  EXPECT_EQ(sub.rejects().total(), 0u);

  // What every reader would drop is refused before it is sent.
  EXPECT_EQ(agent.Write(Heartbeat("agent-r2", NodeKind::kAgent)).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(agent.Write(Heartbeat("agent-r1", NodeKind::kMapper)).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(mapper.Write(Heartbeat("agent-r1", NodeKind::kAgent)).code(),
            StatusCode::kInvalidArgument);
  agent_options.robot = "robot 1";
  EXPECT_EQ(MakePublisherStatus<StatusMsg>(agent_options).code(), StatusCode::kInvalidArgument);
}

// What a robot's credentials can still do (DDS Security grants it its own partition): write any
// heartbeat from there. Only its own agent's is taken.
TEST_F(PubSubTest, AHeartbeatItsWriterMayNotPublishIsRefusedAndCounted) {
  using C = Codec<StatusMsg>;
  auto from_r1 = TypedWriter<C::Wire>::Create(pub_participant_, C::Descriptor(), C::kTopic,
                                              C::Qos(), RobotPartition(TestPartition(), "r1"));
  auto plain = TypedWriter<C::Wire>::Create(pub_participant_, C::Descriptor(), C::kTopic, C::Qos(),
                                            TestPartition());
  ASSERT_TRUE(from_r1.ok() && plain.ok());
  Subscriber<StatusMsg> sub = MakeSubscriber<StatusMsg>();
  ASSERT_TRUE(from_r1->WaitForReaders(1, kMatchTimeout).ok());
  ASSERT_TRUE(plain->WaitForReaders(1, kMatchTimeout).ok());
  auto sample = [](const char* node, tagfleet_wire_NodeKind kind) {
    tagfleet_wire_NodeStatus s{};
    std::snprintf(s.node, sizeof s.node, "%s", node);
    s.kind = kind;
    s.state = tagfleet_wire_STATE_RUNNING;
    return s;
  };
  // One instance (node) each: keep-last 1 would let one replace another before the take.
  ASSERT_TRUE(from_r1->Write(sample("agent-r1", tagfleet_wire_NODE_AGENT)).ok());  // taken
  ASSERT_TRUE(from_r1->Write(sample("agent-r2", tagfleet_wire_NODE_AGENT)).ok());  // r1 as r2
  ASSERT_TRUE(from_r1->Write(sample("mapper", tagfleet_wire_NODE_MAPPER)).ok());   // as a service
  ASSERT_TRUE(plain->Write(sample("agent-r3", tagfleet_wire_NODE_AGENT)).ok());    // no robot's
  ASSERT_TRUE(plain->Write(sample("inv", tagfleet_wire_NODE_INVENTORY)).ok());     // taken
  std::vector<StatusMsg> got = TakeUntilHandled(sub, 5);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end(),
            [](const StatusMsg& x, const StatusMsg& y) { return x.node < y.node; });
  EXPECT_EQ(got[0].node, "agent-r1");
  EXPECT_EQ(got[1].node, "inv");
  EXPECT_EQ(sub.rejects().count(RejectReason::kRobotMismatch), 3u);
  EXPECT_EQ(sub.rejects().total(), 3u);
}

// Without a partition (as the fleet tests and a default deployment run), the plain partition is
// Cyclone's default one, and the reader's empty name in its list must still match its writers.
TEST_F(PubSubTest, HeartbeatsOfTheDefaultPartitionAndOfRobotsArriveTogether) {
  const std::string robot = "p" + std::to_string(getpid());
  PublisherOptions agent_options;
  agent_options.robot = robot;
  auto agent = Publisher<StatusMsg>::Create(pub_participant_, agent_options);
  auto mapper = Publisher<StatusMsg>::Create(pub_participant_, PublisherOptions{});
  auto sub = Subscriber<StatusMsg>::Create(sub_participant_, SubscriberOptions{});
  ASSERT_TRUE(agent.ok() && mapper.ok() && sub.ok());
  ASSERT_TRUE(agent->WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(mapper->WaitForSubscribers(1, kMatchTimeout).ok());
  const std::string mapper_node = "mapper-" + robot;
  ASSERT_TRUE(agent->Write(Heartbeat(AgentNodeName(robot), NodeKind::kAgent)).ok());
  ASSERT_TRUE(mapper->Write(Heartbeat(mapper_node, NodeKind::kMapper)).ok());
  bool agent_seen = false, mapper_seen = false;
  EXPECT_TRUE(Eventually([&] {
    StatusOr<std::vector<StatusMsg>> batch = sub->Take();
    if (batch.ok()) {
      for (const StatusMsg& m : *batch) {
        agent_seen = agent_seen || m.node == AgentNodeName(robot);
        mapper_seen = mapper_seen || m.node == mapper_node;
      }
    }
    return agent_seen && mapper_seen;
  })) << "agent "
      << agent_seen << ", mapper " << mapper_seen;
}

TEST_F(PubSubTest, SeededSequenceMakesResendsStale) {
  Publisher<OdometryMsg> pub = MakePublisher<OdometryMsg>();
  Subscriber<OdometryMsg> sub = MakeSubscriber<OdometryMsg>();
  sub.SeedSequence("robot-1", 10, 10.0);  // as recovered from the mapper's log
  ASSERT_TRUE(pub.WaitForSubscribers(1, kMatchTimeout).ok());
  for (uint64_t seq = 9; seq <= 12; ++seq) {
    ASSERT_TRUE(pub.Write(OdometryMsg{"robot-1", seq, static_cast<double>(seq), {}}).ok());
  }
  std::vector<OdometryMsg> got = TakeUntilHandled(sub, 4);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].seq, 11u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kStaleSeq), 2u);
}

// A raw inquiry sample with one antenna and one read.
struct RawInquiry {
  RawInquiry(const char* antenna, const char* epc, uint32_t count, uint64_t seq) {
    std::snprintf(sample.robot, sizeof sample.robot, "%s", "robot-1");
    sample.seq = seq;
    sample.stamp_s = static_cast<double>(seq);
    std::snprintf(reads[0].epc, sizeof reads[0].epc, "%s", epc);
    reads[0].count = count;
    reads[1] = reads[0];
    reads[1].epc[23] = 'F';
    std::snprintf(antenna_reads.name, sizeof antenna_reads.name, "%s", antenna);
    antenna_reads.reads = {2, 2, reads, false};
    sample.antennas = {1, 1, &antenna_reads, false};
  }
  // The sample points into this object.
  RawInquiry(const RawInquiry&) = delete;
  RawInquiry& operator=(const RawInquiry&) = delete;
  tagfleet_wire_TagRead reads[2]{};
  tagfleet_wire_AntennaReads antenna_reads{};
  tagfleet_wire_Inquiry sample{};
};

TEST_F(PubSubTest, BadInquiriesAreDroppedAndCountedPerReason) {
  slam::TagDictionary receiver;
  SubscriberOptions options;
  options.known_antennas = {"left", "right"};
  options.dictionary = &receiver;
  options.limits.max_reads_per_antenna = 1;  // so that two reads are "oversized"
  auto raw = MakeRawWriter<InquiryMsg>();
  Subscriber<InquiryMsg> sub = MakeSubscriber<InquiryMsg>(options);
  ASSERT_TRUE(raw.WaitForReaders(1, kMatchTimeout).ok());
  auto write = [&](RawInquiry&& r, uint32_t n_reads = 1) {
    r.antenna_reads.reads._length = n_reads;
    ASSERT_TRUE(raw.Write(r.sample).ok());
  };
  write(RawInquiry("left", kEpcA, 3, 1));                          // accepted
  write(RawInquiry("mast", kEpcA, 3, 2));                          // unknown antenna
  write(RawInquiry("left", "3034F87DE4000000000000ZZ", 3, 3));     // malformed EPC
  write(RawInquiry("left", "3034F87DE40000000000", 3, 4));         // short EPC
  write(RawInquiry("left", kEpcA, 0, 5));                          // zero count
  write(RawInquiry("left", kEpcA, static_cast<uint32_t>(-1), 6));  // "negative" count
  write(RawInquiry("left", kEpcA, 3, 7), 2);                       // oversized list
  write(RawInquiry("right", kEpcB, 2, 8));                         // accepted
  std::vector<InquiryMsg> got = TakeUntilHandled(sub, 8);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].inquiry.fingerprint.antennas[1].size(), 1u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kUnknownAntenna), 1u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kMalformedEpc), 2u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kBadCount), 2u);
  EXPECT_EQ(sub.rejects().count(RejectReason::kOversizedList), 1u);
  // Dropped samples never reach the dictionary: only A and B are known.
  EXPECT_EQ(receiver.size(), 2u);
}

TEST_F(PubSubTest, RequestReplyWithClientFilter) {
  Publisher<InventoryRequestMsg> requests = MakePublisher<InventoryRequestMsg>();
  Subscriber<InventoryRequestMsg> service = MakeSubscriber<InventoryRequestMsg>();
  Publisher<InventoryReplyMsg> replies = MakePublisher<InventoryReplyMsg>();
  SubscriberOptions mine;
  mine.only_client_id = "client-a";
  Subscriber<InventoryReplyMsg> client = MakeSubscriber<InventoryReplyMsg>(mine);
  ASSERT_TRUE(requests.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(replies.WaitForSubscribers(1, kMatchTimeout).ok());

  InventoryRequestMsg request;
  request.client_id = "client-a";
  request.kind = QueryKind::kWhere;
  request.epc = E(kEpcA);
  for (uint64_t id = 1; id <= 3; ++id) {
    request.request_id = id;
    ASSERT_TRUE(requests.Write(request).ok());
  }
  // Each request is its own instance, so keep-last 1 loses none of them.
  std::vector<InventoryRequestMsg> received = TakeAtLeast(service, 3);
  ASSERT_EQ(received.size(), 3u);
  for (const InventoryRequestMsg& r : received) {
    InventoryReplyMsg reply;
    reply.client_id = r.client_id;
    reply.request_id = r.request_id;
    reply.status = ReplyStatus::kNotFound;
    ASSERT_TRUE(replies.Write(reply).ok());
    reply.client_id = "client-b";
    ASSERT_TRUE(replies.Write(reply).ok());
  }
  std::vector<InventoryReplyMsg> got = TakeAtLeast(client, 3);
  ASSERT_EQ(got.size(), 3u);
  for (const InventoryReplyMsg& r : got) EXPECT_EQ(r.client_id, "client-a");
  EXPECT_EQ(client.rejects().total(), 0u);
}

TEST_F(PubSubTest, WaitSetWakesOnDataAndOnWake) {
  Publisher<StatusMsg> pub = MakePublisher<StatusMsg>();
  Subscriber<StatusMsg> sub = MakeSubscriber<StatusMsg>();
  StatusOr<WaitSet> waitset = WaitSet::Create(sub_participant_);
  ASSERT_TRUE(waitset.ok());
  ASSERT_TRUE(waitset->Attach(sub.read_condition()).ok());

  StatusOr<bool> woke = waitset->Wait(milliseconds(20));
  ASSERT_TRUE(woke.ok());
  EXPECT_FALSE(*woke);

  std::thread waker([&] { EXPECT_TRUE(waitset->Wake().ok()); });
  woke = waitset->Wait(milliseconds(5000));
  waker.join();
  ASSERT_TRUE(woke.ok());
  EXPECT_TRUE(*woke);

  StatusMsg msg;
  msg.node = "mapper-1";
  msg.kind = NodeKind::kMapper;
  ASSERT_TRUE(pub.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(pub.Write(msg).ok());
  woke = waitset->Wait(milliseconds(5000));
  ASSERT_TRUE(woke.ok());
  EXPECT_TRUE(*woke);
  StatusOr<std::vector<StatusMsg>> taken = sub.Take();
  ASSERT_TRUE(taken.ok());
  EXPECT_EQ(taken->size(), 1u);
}

TEST_F(PubSubTest, PartitionsIsolate) {
  PublisherOptions elsewhere;
  elsewhere.partition = TestPartition() + "-other";
  StatusOr<Publisher<AckMsg>> other = Publisher<AckMsg>::Create(pub_participant_, elsewhere);
  ASSERT_TRUE(other.ok());
  Publisher<AckMsg> same = MakePublisher<AckMsg>();
  Subscriber<AckMsg> sub = MakeSubscriber<AckMsg>();
  ASSERT_TRUE(same.WaitForSubscribers(1, kMatchTimeout).ok());
  ASSERT_TRUE(other->Write(AckMsg{"robot-9", 1, 1, 1}).ok());
  ASSERT_TRUE(same.Write(AckMsg{"robot-1", 1, 1, 1}).ok());
  std::vector<AckMsg> got = TakeAtLeast(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].robot, "robot-1");
  StatusOr<uint32_t> matched = other->MatchedSubscribers();
  ASSERT_TRUE(matched.ok());
  EXPECT_EQ(*matched, 0u);
}

// Cyclone's serializer checks enum bounds, so validation never sees such a value from Cyclone.
TEST_F(PubSubTest, EnumValueOutsideTheTypeNeverReachesTheReader) {
  auto raw = MakeRawWriter<StatusMsg>();
  Subscriber<StatusMsg> sub = MakeSubscriber<StatusMsg>();
  ASSERT_TRUE(raw.WaitForReaders(1, kMatchTimeout).ok());
  tagfleet_wire_NodeStatus s{};
  s.kind = tagfleet_wire_NODE_MAPPER;  // a raw writer in the plain partition is not an agent's
  std::snprintf(s.node, sizeof s.node, "%s", "node-1");
  const int raw_state = 17;  // planted bytewise: a static_cast would be undefined behaviour
  std::memcpy(&s.state, &raw_state, sizeof raw_state);
  {
    // Cyclone 0.10.2 leaks its serialization buffer when dds_write refuses a sample.
    [[maybe_unused]] ScopedLeakCheckOff leak_check_off;
    EXPECT_EQ(raw.Write(s).code(), StatusCode::kInvalidArgument);
  }
  s.state = tagfleet_wire_STATE_RUNNING;
  std::snprintf(s.node, sizeof s.node, "%s", "node-2");
  ASSERT_TRUE(raw.Write(s).ok());
  std::vector<StatusMsg> got = TakeAtLeast(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].node, "node-2");
}

TEST_F(PubSubTest, SequenceBeyondItsWireBoundIsRefusedByCyclone) {
  auto raw = MakeRawWriter<InquiryMsg>();
  std::vector<tagfleet_wire_AntennaReads> antennas(tagfleet_wire_MAX_ANTENNAS + 1);
  for (size_t i = 0; i < antennas.size(); ++i) {
    std::snprintf(antennas[i].name, sizeof antennas[i].name, "a%zu", i);
  }
  tagfleet_wire_Inquiry s{};
  std::snprintf(s.robot, sizeof s.robot, "%s", "robot-1");
  s.seq = 1;
  const auto n = static_cast<uint32_t>(antennas.size());
  s.antennas = {n, n, antennas.data(), false};
  EXPECT_EQ(raw.Write(s).code(), StatusCode::kInvalidArgument);
  s.antennas._length = n - 1;
  EXPECT_TRUE(raw.Write(s).ok());
}

TEST_F(PubSubTest, FullKeepAllReaderMakesWriteUnavailable) {
  // The inquiry profile in miniature: keep-all, two unread samples at most.
  QosProfile tiny = LosslessStreamProfile(2, 4, 8);
  tiny.max_blocking_time_s = 0.020;
  using C = Codec<OdometryMsg>;
  auto writer = TypedWriter<C::Wire>::Create(pub_participant_, C::Descriptor(), "tagfleet/flow",
                                             tiny, TestPartition());
  auto reader = TypedReader<C::Wire>::Create(sub_participant_, C::Descriptor(), "tagfleet/flow",
                                             tiny, TestPartition());
  ASSERT_TRUE(writer.ok() && reader.ok());
  ASSERT_TRUE(writer->WaitForReaders(1, kMatchTimeout).ok());
  tagfleet_wire_Odometry s{};
  std::snprintf(s.robot, sizeof s.robot, "%s", "r1");
  Status last;
  int written = 0;
  for (; written < 50; ++written) {
    s.seq = static_cast<uint64_t>(written) + 1;
    last = writer->Write(s);
    if (!last.ok()) break;
  }
  EXPECT_EQ(last.code(), StatusCode::kUnavailable) << last.ToString();
  EXPECT_LT(written, 50);
  // Nothing was lost: the reader holds the oldest samples, in order.
  std::vector<uint64_t> seqs;
  StatusOr<size_t> taken = reader->Take(100, [&](const C::Wire& w, const dds_sample_info_t& info) {
    if (info.valid_data) seqs.push_back(w.seq);
  });
  ASSERT_TRUE(taken.ok());
  ASSERT_FALSE(seqs.empty());
  EXPECT_EQ(seqs.front(), 1u);
  for (size_t i = 1; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], seqs[i - 1] + 1);
}

}  // namespace
}  // namespace tagfleet::transport
