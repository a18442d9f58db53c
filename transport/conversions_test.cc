#include "transport/conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "transport/validation.h"

namespace tagfleet::transport {
namespace {

slam::Epc E(const char* hex) { return *slam::Epc::Parse(hex); }

constexpr const char* kEpcA = "3034F87DE40000000000000A";
constexpr const char* kEpcB = "3034F87DE40000000000000B";
constexpr const char* kEpcC = "3034F87DE40000000000000C";

void ExpectPoseEq(const slam::Pose2& a, const slam::Pose2& b) {
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_EQ(a.theta_rad, b.theta_rad);
}

TagMapEntryMsg SampleEntry(const char* epc) {
  TagMapEntryMsg e;
  e.epc = E(epc);
  e.x_m = 12.5;
  e.y_m = -3.25;
  e.cov_xx_m2 = 0.04;
  e.cov_xy_m2 = 0.001;
  e.cov_yy_m2 = 0.09;
  e.n_reads = 17;
  e.last_seen_s = 1234.5;
  e.last_robot = "robot-2";
  e.map_version = 9;
  return e;
}

TEST(ConversionsTest, InquiryRoundTripMapsThroughBothDictionaries) {
  slam::TagDictionary sender;
  const slam::TagIndex a = sender.Intern(E(kEpcA));
  const slam::TagIndex b = sender.Intern(E(kEpcB));
  const slam::TagIndex c = sender.Intern(E(kEpcC));
  InquiryMsg msg;
  msg.seq = 42;
  msg.antenna_names = {"left", "right"};
  msg.inquiry.robot = "robot-1";
  msg.inquiry.stamp_s = 17.25;
  msg.inquiry.fingerprint.antennas = {{{a, 3}, {c, 1}}, {{b, 7}}};

  InquiryWire wire;
  ASSERT_TRUE(ToWire(msg, sender, &wire).ok());
  EXPECT_STREQ(wire.sample.robot, "robot-1");
  ASSERT_EQ(wire.sample.antennas._length, 2u);
  EXPECT_STREQ(wire.sample.antennas._buffer[0].reads._buffer[1].epc, kEpcC);

  // The receiver lists its antennas in another order and already knows a different tag.
  slam::TagDictionary receiver;
  receiver.Intern(E("AAAAAAAAAAAAAAAAAAAAAAAA"));
  const std::vector<std::string> known = {"right", "left", "rear"};
  StatusOr<InquiryMsg> back = FromWire(wire.sample, known, receiver);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->seq, 42u);
  EXPECT_EQ(back->robot(), "robot-1");
  EXPECT_EQ(back->inquiry.stamp_s, 17.25);
  EXPECT_EQ(back->antenna_names, known);
  ASSERT_EQ(back->inquiry.fingerprint.antennas.size(), 3u);
  const auto& right = back->inquiry.fingerprint.antennas[0];
  const auto& left = back->inquiry.fingerprint.antennas[1];
  EXPECT_TRUE(back->inquiry.fingerprint.antennas[2].empty());
  ASSERT_EQ(right.size(), 1u);
  EXPECT_EQ(receiver.epc(right[0].tag), E(kEpcB));
  EXPECT_EQ(right[0].count, 7u);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_TRUE(slam::IsCanonical(left));
  EXPECT_EQ(receiver.epc(left[0].tag), E(kEpcA));
  EXPECT_EQ(left[0].count, 3u);
  EXPECT_EQ(receiver.epc(left[1].tag), E(kEpcC));
  EXPECT_EQ(receiver.size(), 4u);
}

TEST(ConversionsTest, InquiryFromWireWithUnknownAntennaLeavesDictionaryUntouched) {
  slam::TagDictionary sender;
  const slam::TagIndex a = sender.Intern(E(kEpcA));
  InquiryMsg msg;
  msg.seq = 1;
  msg.antenna_names = {"left", "mast"};
  msg.inquiry.robot = "r";
  msg.inquiry.fingerprint.antennas = {{{a, 1}}, {{a, 2}}};
  InquiryWire wire;
  ASSERT_TRUE(ToWire(msg, sender, &wire).ok());
  slam::TagDictionary receiver;
  StatusOr<InquiryMsg> back = FromWire(wire.sample, {"left", "right"}, receiver);
  EXPECT_FALSE(back.ok());
  EXPECT_EQ(receiver.size(), 0u);
}

TEST(ConversionsTest, InquiryToWireRejectsWhatDoesNotFit) {
  slam::TagDictionary dict;
  const slam::TagIndex a = dict.Intern(E(kEpcA));
  InquiryMsg msg;
  msg.seq = 1;
  msg.inquiry.robot = "r";
  msg.antenna_names = {"left"};
  msg.inquiry.fingerprint.antennas = {{{a, 1}}};
  InquiryWire wire;
  ASSERT_TRUE(ToWire(msg, dict, &wire).ok());

  InquiryMsg unknown_tag = msg;
  unknown_tag.inquiry.fingerprint.antennas[0][0].tag = 5;
  EXPECT_EQ(ToWire(unknown_tag, dict, &wire).code(), StatusCode::kInvalidArgument);

  InquiryMsg long_robot = msg;
  long_robot.inquiry.robot = std::string(65, 'r');
  EXPECT_EQ(ToWire(long_robot, dict, &wire).code(), StatusCode::kInvalidArgument);

  InquiryMsg names_mismatch = msg;
  names_mismatch.antenna_names.push_back("right");
  EXPECT_EQ(ToWire(names_mismatch, dict, &wire).code(), StatusCode::kInvalidArgument);

  InquiryMsg too_many_reads = msg;
  too_many_reads.inquiry.fingerprint.antennas[0].assign(tagfleet_wire_MAX_READS_PER_ANTENNA + 1,
                                                        slam::TagCount{a, 1});
  EXPECT_EQ(ToWire(too_many_reads, dict, &wire).code(), StatusCode::kInvalidArgument);
}

TEST(ConversionsTest, OdometryRoundTrip) {
  OdometryMsg msg{"robot_7", 1000, 3.5, slam::Pose2(1.0, -2.0, 0.5)};
  OdometryWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  StatusOr<OdometryMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->robot, msg.robot);
  EXPECT_EQ(back->seq, msg.seq);
  EXPECT_EQ(back->stamp_s, msg.stamp_s);
  ExpectPoseEq(back->pose, msg.pose);
}

TEST(ConversionsTest, AckRoundTrip) {
  AckMsg msg{"robot.3", 0xdeadbeefcafeULL, 77, 1234};
  AckWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  StatusOr<AckMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, msg);
}

TEST(ConversionsTest, TrajectoryRoundTrip) {
  TrajectoryMsg msg;
  msg.robot = "r1";
  msg.graph_version = 12;
  msg.latest_stamp_s = 20.0;
  msg.latest_pose = slam::Pose2(5, 6, 0.1);
  msg.omitted_nodes = 4000;
  for (int i = 0; i < 100; ++i) {
    msg.nodes.stamps_s.push_back(0.1 * i);
    msg.nodes.poses.emplace_back(i, -i, 0.01 * i);
  }
  TrajectoryWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  StatusOr<TrajectoryMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->robot, "r1");
  EXPECT_EQ(back->graph_version, 12u);
  EXPECT_EQ(back->omitted_nodes, 4000u);
  EXPECT_EQ(back->latest_stamp_s, 20.0);
  ExpectPoseEq(back->latest_pose, msg.latest_pose);
  ASSERT_EQ(back->nodes.size(), 100u);
  EXPECT_EQ(back->nodes.stamps_s, msg.nodes.stamps_s);
  for (size_t i = 0; i < 100; ++i) ExpectPoseEq(back->nodes.poses[i], msg.nodes.poses[i]);

  msg.nodes.stamps_s.pop_back();
  EXPECT_EQ(ToWire(msg, &wire).code(), StatusCode::kInvalidArgument);
}

TEST(ConversionsTest, TagMapEntryRoundTrip) {
  const TagMapEntryMsg msg = SampleEntry(kEpcA);
  TagMapEntryWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  EXPECT_STREQ(wire.sample.epc, kEpcA);
  StatusOr<TagMapEntryMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, msg);
}

TEST(ConversionsTest, TagMapEntryStateRoundTripsForEveryState) {
  for (slam::TagState state : slam::kTagStates) {
    TagMapEntryMsg msg = SampleEntry(kEpcA);
    msg.state = state;
    TagMapEntryWire wire;
    ASSERT_TRUE(ToWire(msg, &wire).ok());
    EXPECT_EQ(static_cast<int>(wire.sample.state), static_cast<int>(state));
    StatusOr<TagMapEntryMsg> back = FromWire(wire.sample);
    ASSERT_TRUE(back.ok()) << slam::TagStateName(state);
    EXPECT_EQ(back->state, state);
    EXPECT_EQ(*back, msg);
  }
}

// What a writer from before the field leaves there (wire_compatibility_test.cc checks that
// Cyclone reads it as 0): present.
TEST(ConversionsTest, TagMapEntryWithoutTheStateFieldIsPresent) {
  TagMapEntryMsg msg = SampleEntry(kEpcA);
  msg.state = slam::TagState::kUnplaced;
  TagMapEntryWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  wire.sample.state = tagfleet_wire_TagState{};
  StatusOr<TagMapEntryMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->state, slam::TagState::kPresent);
}

TEST(ConversionsTest, TagMapEntryWithAStateOutsideTheVocabularyIsRefused) {
  TagMapEntryWire wire;
  ASSERT_TRUE(ToWire(SampleEntry(kEpcA), &wire).ok());
  const int32_t bogus = 4;
  std::memcpy(&wire.sample.state, &bogus, sizeof(bogus));
  EXPECT_EQ(FromWire(wire.sample).status().code(), StatusCode::kInvalidArgument);
}

TEST(ConversionsTest, InventoryRequestRoundTripForEveryKind) {
  InventoryRequestMsg where;
  where.client_id = "cli";
  where.request_id = 5;
  where.kind = QueryKind::kWhere;
  where.epc = E(kEpcB);
  where.limit = 1;
  InventoryRequestMsg near;
  near.client_id = "cli";
  near.request_id = 6;
  near.kind = QueryKind::kNear;
  near.x_m = 1.5;
  near.y_m = 2.5;
  near.radius_m = 3.0;
  near.limit = 50;
  InventoryRequestMsg box;
  box.client_id = "cli";
  box.request_id = 7;
  box.kind = QueryKind::kBox;
  box.x0_m = -1;
  box.y0_m = -2;
  box.x1_m = 3;
  box.y1_m = 4;
  InventoryRequestMsg filtered = box;
  filtered.state_mask =
      slam::TagStateBit(slam::TagState::kMoved) | slam::TagStateBit(slam::TagState::kMissing);
  for (const InventoryRequestMsg& msg : {where, near, box, filtered}) {
    InventoryRequestWire wire;
    ASSERT_TRUE(ToWire(msg, &wire).ok());
    StatusOr<InventoryRequestMsg> back = FromWire(wire.sample);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(*back, msg);
  }
}

TEST(ConversionsTest, InventoryReplyRoundTrip) {
  InventoryReplyMsg msg;
  msg.client_id = "cli";
  msg.request_id = 99;
  msg.status = ReplyStatus::kNotFound;
  msg.message = "no such tag";
  msg.map_version = 3;
  msg.results = {SampleEntry(kEpcA), SampleEntry(kEpcC)};
  msg.results[1].state = slam::TagState::kUnplaced;
  InventoryReplyWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  StatusOr<InventoryReplyMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, msg);

  msg.message = std::string(300, 'x');
  EXPECT_EQ(ToWire(msg, &wire).code(), StatusCode::kInvalidArgument);
}

TEST(ConversionsTest, StatusRoundTrip) {
  StatusMsg msg;
  msg.node = "mapper-0";
  msg.kind = NodeKind::kMapper;
  msg.state = NodeState::kDegraded;
  msg.stamp_s = 99.5;
  msg.detail = "optimiser behind by 3 s";
  msg.counters = {{"inquiries_accepted", 1000}, {"rejected_stale_seq", 4}};
  NodeStatusWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  StatusOr<StatusMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, msg);
}

// A sample that never went through deserialization may carry an enum value outside its
// enumeration: refused, read as an integer (loading it as the enum type would be undefined).
TEST(ConversionsTest, StatusWithAnEnumValueOutsideItsEnumerationIsRefused) {
  StatusMsg msg;
  msg.node = "mapper-0";
  NodeStatusWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  const int32_t bogus = 1552339885;
  std::memcpy(&wire.sample.state, &bogus, sizeof(bogus));
  EXPECT_FALSE(FromWire(wire.sample).ok());
}

TEST(ConversionsTest, WireStringStopsAtTerminatorAndFlagsItsAbsence) {
  char field[4] = {'a', 'b', '\0', 'z'};
  bool terminated = false;
  EXPECT_EQ(WireString(field, &terminated), "ab");
  EXPECT_TRUE(terminated);
  char full[3] = {'a', 'b', 'c'};
  EXPECT_EQ(WireString(full, &terminated), "");
  EXPECT_FALSE(terminated);
}

}  // namespace
}  // namespace tagfleet::transport
