#include "transport/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <ostream>
#include <set>
#include <type_traits>
#include <vector>

#include "transport/sequence_tracker.h"

namespace tagfleet::transport {

// Readable failure messages for CheckResult comparisons.
void PrintTo(const Rejection& r, std::ostream* os) {
  *os << RejectReasonName(r.reason) << " (" << r.detail << ")";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kEpcA = "3034F87DE40000000000000A";
constexpr const char* kEpcB = "3034f87de40000000000000b";  // lower case is valid too

template <size_t N>
void Set(char (&field)[N], const char* text) {
  std::snprintf(field, N, "%s", text);
}

// Plants an integer outside the enumerators the way a foreign sender's bytes would arrive; a
// static_cast would itself be undefined behaviour.
template <typename E>
void SetRawEnum(E& field, std::underlying_type_t<E> value) {
  std::memcpy(&field, &value, sizeof value);
}

std::optional<RejectReason> ReasonOf(const CheckResult& r) {
  if (!r) return std::nullopt;
  return r->reason;
}

// A valid two-antenna inquiry whose buffers the test may edit.
struct InquiryFixture {
  InquiryFixture() {
    Set(sample.robot, "robot-1");
    sample.seq = 1;
    sample.stamp_s = 10.0;
    left_reads = {MakeRead(kEpcA, 3), MakeRead(kEpcB, 1)};
    right_reads = {MakeRead(kEpcA, 2)};
    antennas.resize(2);
    Set(antennas[0].name, "left");
    Set(antennas[1].name, "right");
    Point();
  }
  static tagfleet_wire_TagRead MakeRead(const char* epc, uint32_t count) {
    tagfleet_wire_TagRead r{};
    Set(r.epc, epc);
    r.count = count;
    return r;
  }
  void Point() {
    antennas[0].reads = {static_cast<uint32_t>(left_reads.size()),
                         static_cast<uint32_t>(left_reads.size()), left_reads.data(), false};
    antennas[1].reads = {static_cast<uint32_t>(right_reads.size()),
                         static_cast<uint32_t>(right_reads.size()), right_reads.data(), false};
    sample.antennas = {static_cast<uint32_t>(antennas.size()),
                       static_cast<uint32_t>(antennas.size()), antennas.data(), false};
  }
  CheckResult Check(const ValidationLimits& limits = {}) {
    Point();
    return CheckInquiry(sample, &known, limits);
  }

  tagfleet_wire_Inquiry sample{};
  std::vector<tagfleet_wire_AntennaReads> antennas;
  std::vector<tagfleet_wire_TagRead> left_reads, right_reads;
  std::vector<std::string> known = {"left", "right"};
};

TEST(IdSyntaxTest, AcceptsOnlyTheDocumentedAlphabetAndLength) {
  EXPECT_TRUE(IsValidId("robot-1", IdKind::kRobot));
  EXPECT_TRUE(IsValidId("A.b_C-9", IdKind::kRobot));
  EXPECT_TRUE(IsValidId(std::string(64, 'x'), IdKind::kRobot));
  EXPECT_FALSE(IsValidId(std::string(65, 'x'), IdKind::kRobot));
  EXPECT_FALSE(IsValidId("", IdKind::kRobot));
  EXPECT_FALSE(IsValidId("robot 1", IdKind::kRobot));
  EXPECT_FALSE(IsValidId("robot/1", IdKind::kRobot));
  EXPECT_FALSE(IsValidId("r\xc3\xb6", IdKind::kRobot));
}

TEST(InquiryCheckTest, ValidInquiryPasses) {
  InquiryFixture f;
  EXPECT_EQ(f.Check(), std::nullopt);
  // Senders do not know the receiver's antennas; the antenna check is skipped for them.
  Set(f.antennas[1].name, "mast");
  f.Point();
  EXPECT_EQ(CheckInquiry(f.sample, nullptr, {}), std::nullopt);
}

TEST(InquiryCheckTest, BadRobotId) {
  InquiryFixture f;
  Set(f.sample.robot, "robot 1");
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadId);
  Set(f.sample.robot, "");
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadId);
}

TEST(InquiryCheckTest, UnterminatedRobotId) {
  InquiryFixture f;
  std::memset(f.sample.robot, 'r', sizeof f.sample.robot);
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadText);
}

TEST(InquiryCheckTest, NonFiniteOrNegativeStamp) {
  InquiryFixture f;
  f.sample.stamp_s = kNaN;
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kNonFinite);
  f.sample.stamp_s = -1.0;
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kOutOfRange);
}

TEST(InquiryCheckTest, SeqZero) {
  InquiryFixture f;
  f.sample.seq = 0;
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kOutOfRange);
}

TEST(InquiryCheckTest, UnknownAntenna) {
  InquiryFixture f;
  Set(f.antennas[1].name, "mast");
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kUnknownAntenna);
}

TEST(InquiryCheckTest, DuplicateAntenna) {
  InquiryFixture f;
  Set(f.antennas[1].name, "left");
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kDuplicateEntry);
}

TEST(InquiryCheckTest, MalformedEpc) {
  InquiryFixture f;
  for (const char* bad : {"3034F87DE40000000000000", "3034F87DE40000000000000G", ""}) {
    Set(f.left_reads[0].epc, bad);
    EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kMalformedEpc) << bad;
  }
}

TEST(InquiryCheckTest, DuplicateEpcOnOneAntennaEvenInOtherCase) {
  InquiryFixture f;
  Set(f.left_reads[1].epc, "3034f87de40000000000000a");
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kDuplicateEntry);
}

TEST(InquiryCheckTest, ZeroOrExcessiveCount) {
  InquiryFixture f;
  f.left_reads[0].count = 0;
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadCount);
  f.left_reads[0].count = 1001;
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadCount);
  f.left_reads[0].count = 1000;
  EXPECT_EQ(f.Check(), std::nullopt);
  // uint32 on the wire: a sender's negative count arrives as a huge one.
  f.left_reads[0].count = static_cast<uint32_t>(-5);
  EXPECT_EQ(ReasonOf(f.Check()), RejectReason::kBadCount);
}

TEST(InquiryCheckTest, OversizedLists) {
  InquiryFixture f;
  ValidationLimits limits;
  limits.max_reads_per_antenna = 1;
  EXPECT_EQ(ReasonOf(f.Check(limits)), RejectReason::kOversizedList);
  limits = {};
  limits.max_antennas = 1;
  EXPECT_EQ(ReasonOf(f.Check(limits)), RejectReason::kOversizedList);
}

tagfleet_wire_Odometry ValidOdometry() {
  tagfleet_wire_Odometry s{};
  Set(s.robot, "r1");
  s.seq = 3;
  s.stamp_s = 1.0;
  s.x_m = 1;
  s.y_m = 2;
  s.theta_rad = 0.3;
  return s;
}

TEST(OdometryCheckTest, NanPoseInfiniteCoordinateAndFarAway) {
  EXPECT_EQ(CheckOdometry(ValidOdometry(), {}), std::nullopt);
  auto s = ValidOdometry();
  s.theta_rad = kNaN;
  EXPECT_EQ(ReasonOf(CheckOdometry(s, {})), RejectReason::kNonFinite);
  s = ValidOdometry();
  s.x_m = kNaN;
  EXPECT_EQ(ReasonOf(CheckOdometry(s, {})), RejectReason::kNonFinite);
  s = ValidOdometry();
  s.y_m = -kInf;
  EXPECT_EQ(ReasonOf(CheckOdometry(s, {})), RejectReason::kNonFinite);
  s = ValidOdometry();
  s.x_m = 2e6;
  EXPECT_EQ(ReasonOf(CheckOdometry(s, {})), RejectReason::kOutOfRange);
  s = ValidOdometry();
  Set(s.robot, "r#1");
  EXPECT_EQ(ReasonOf(CheckOdometry(s, {})), RejectReason::kBadId);
}

TEST(AckCheckTest, IncarnationMustBeSet) {
  tagfleet_wire_Ack s{};
  Set(s.robot, "r1");
  s.mapper_incarnation = 5;
  EXPECT_EQ(CheckAck(s, {}), std::nullopt);
  s.mapper_incarnation = 0;
  EXPECT_EQ(ReasonOf(CheckAck(s, {})), RejectReason::kOutOfRange);
}

TEST(TrajectoryCheckTest, NodesMustBeFiniteOrderedAndBounded) {
  std::vector<tagfleet_wire_StampedPose2> nodes = {{0.0, 0, 0, 0}, {1.0, 1, 0, 0}, {2.0, 2, 0, 0}};
  tagfleet_wire_Trajectory s{};
  Set(s.robot, "r1");
  s.latest = {2.5, 2.5, 0, 0};
  auto point = [&] { s.nodes = {3, 3, nodes.data(), false}; };
  point();
  EXPECT_EQ(CheckTrajectory(s, {}), std::nullopt);
  nodes[1].stamp_s = 0.0;
  EXPECT_EQ(ReasonOf(CheckTrajectory(s, {})), RejectReason::kStampBackwards);
  nodes[1].stamp_s = 1.0;
  nodes[2].theta_rad = kNaN;
  EXPECT_EQ(ReasonOf(CheckTrajectory(s, {})), RejectReason::kNonFinite);
  nodes[2].theta_rad = 0;
  s.latest.stamp_s = 1.5;
  EXPECT_EQ(ReasonOf(CheckTrajectory(s, {})), RejectReason::kStampBackwards);
  s.latest.stamp_s = 2.5;
  ValidationLimits limits;
  limits.max_trajectory_nodes = 2;
  EXPECT_EQ(ReasonOf(CheckTrajectory(s, limits)), RejectReason::kOversizedList);
}

tagfleet_wire_TagMapEntry ValidEntry() {
  tagfleet_wire_TagMapEntry s{};
  Set(s.epc, kEpcA);
  s.x_m = 1;
  s.y_m = 2;
  s.cov_xx_m2 = 0.04;
  s.cov_xy_m2 = 0.01;
  s.cov_yy_m2 = 0.04;
  s.n_reads = 3;
  s.last_seen_s = 5;
  Set(s.last_robot, "r1");
  return s;
}

TEST(TagMapEntryCheckTest, EpcCovarianceAndReads) {
  EXPECT_EQ(CheckTagMapEntry(ValidEntry(), {}), std::nullopt);
  auto s = ValidEntry();
  Set(s.epc, "nope");
  EXPECT_EQ(ReasonOf(CheckTagMapEntry(s, {})), RejectReason::kMalformedEpc);
  s = ValidEntry();
  s.cov_xy_m2 = 0.05;  // |cov_xy| > sqrt(cov_xx cov_yy): not a covariance
  EXPECT_EQ(ReasonOf(CheckTagMapEntry(s, {})), RejectReason::kOutOfRange);
  s = ValidEntry();
  s.cov_xx_m2 = kNaN;
  EXPECT_EQ(ReasonOf(CheckTagMapEntry(s, {})), RejectReason::kNonFinite);
  s = ValidEntry();
  s.n_reads = 0;
  EXPECT_EQ(ReasonOf(CheckTagMapEntry(s, {})), RejectReason::kBadCount);
}

TEST(TagMapEntryCheckTest, EveryStateOfTheVocabularyPassesAnyOtherIsOutOfRange) {
  for (auto state : {tagfleet_wire_TAG_PRESENT, tagfleet_wire_TAG_MOVED, tagfleet_wire_TAG_MISSING,
                     tagfleet_wire_TAG_UNPLACED}) {
    auto s = ValidEntry();
    s.state = state;
    EXPECT_EQ(CheckTagMapEntry(s, {}), std::nullopt) << state;
  }
  for (int32_t bogus : {4, -1, 1 << 20}) {
    auto s = ValidEntry();
    std::memcpy(&s.state, &bogus, sizeof(bogus));
    const CheckResult r = CheckTagMapEntry(s, {});
    EXPECT_EQ(ReasonOf(r), RejectReason::kOutOfRange) << bogus;
    if (r) {
      EXPECT_EQ(r->detail, "unknown tag state");
    }
  }
}

tagfleet_wire_InventoryRequest ValidRequest(tagfleet_wire_QueryKind kind) {
  tagfleet_wire_InventoryRequest s{};
  Set(s.client_id, "cli");
  s.request_id = 1;
  s.kind = kind;
  Set(s.epc, kEpcA);
  s.radius_m = 1.0;
  s.x1_m = 1.0;
  s.y1_m = 1.0;
  s.limit = 10;
  return s;
}

TEST(InventoryRequestCheckTest, PerKindRules) {
  for (auto kind : {tagfleet_wire_QUERY_WHERE, tagfleet_wire_QUERY_NEAR, tagfleet_wire_QUERY_BOX}) {
    EXPECT_EQ(CheckInventoryRequest(ValidRequest(kind), {}), std::nullopt) << kind;
  }
  auto s = ValidRequest(tagfleet_wire_QUERY_WHERE);
  Set(s.epc, "");
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kMalformedEpc);
  s = ValidRequest(tagfleet_wire_QUERY_NEAR);
  s.radius_m = -1;
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kOutOfRange);
  s = ValidRequest(tagfleet_wire_QUERY_BOX);
  s.x0_m = 2.0;
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kOutOfRange);
  s = ValidRequest(tagfleet_wire_QUERY_NEAR);
  s.limit = 0;
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kOutOfRange);
  s = ValidRequest(tagfleet_wire_QUERY_BOX);
  s.y1_m = kNaN;
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kNonFinite);
  s = ValidRequest(tagfleet_wire_QUERY_BOX);
  Set(s.client_id, "a b");
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kBadId);
}

TEST(InventoryRequestCheckTest, StateMaskNamesOnlyKnownStates) {
  auto s = ValidRequest(tagfleet_wire_QUERY_BOX);
  s.state_mask = (1u << tagfleet_wire_TAG_UNPLACED) | (1u << tagfleet_wire_TAG_PRESENT);
  EXPECT_EQ(CheckInventoryRequest(s, {}), std::nullopt);
  s.state_mask = 0xf;
  EXPECT_EQ(CheckInventoryRequest(s, {}), std::nullopt);
  s.state_mask = 1u << 4;
  EXPECT_EQ(ReasonOf(CheckInventoryRequest(s, {})), RejectReason::kOutOfRange);
}

TEST(InventoryReplyCheckTest, AResultWithAnUnknownStateRejectsTheReply) {
  std::vector<tagfleet_wire_TagMapEntry> results = {ValidEntry(), ValidEntry()};
  const int32_t bogus = 9;
  std::memcpy(&results[1].state, &bogus, sizeof(bogus));
  tagfleet_wire_InventoryReply s{};
  Set(s.client_id, "cli");
  s.status = tagfleet_wire_REPLY_OK;
  s.results = {2, 2, results.data(), false};
  const CheckResult r = CheckInventoryReply(s, {});
  EXPECT_EQ(ReasonOf(r), RejectReason::kOutOfRange);
  if (r) {
    EXPECT_EQ(r->detail, "result 1: unknown tag state");
  }
}

TEST(InventoryReplyCheckTest, ResultsAndMessage) {
  std::vector<tagfleet_wire_TagMapEntry> results = {ValidEntry(), ValidEntry()};
  tagfleet_wire_InventoryReply s{};
  Set(s.client_id, "cli");
  s.status = tagfleet_wire_REPLY_OK;
  s.results = {2, 2, results.data(), false};
  EXPECT_EQ(CheckInventoryReply(s, {}), std::nullopt);
  Set(s.message, "line\nbreak");
  EXPECT_EQ(ReasonOf(CheckInventoryReply(s, {})), RejectReason::kBadText);
  Set(s.message, "");
  results[1].x_m = kInf;
  EXPECT_EQ(ReasonOf(CheckInventoryReply(s, {})), RejectReason::kNonFinite);
  results[1].x_m = 0;
  ValidationLimits limits;
  limits.max_query_results = 1;
  EXPECT_EQ(ReasonOf(CheckInventoryReply(s, limits)), RejectReason::kOversizedList);
}

TEST(NodeStatusCheckTest, CountersAndEnums) {
  std::vector<tagfleet_wire_Counter> counters(2);
  Set(counters[0].name, "accepted");
  Set(counters[1].name, "rejected");
  tagfleet_wire_NodeStatus s{};
  Set(s.node, "agent-1");
  s.kind = tagfleet_wire_NODE_AGENT;
  s.state = tagfleet_wire_STATE_RUNNING;
  s.stamp_s = 3;
  s.counters = {2, 2, counters.data(), false};
  EXPECT_EQ(CheckNodeStatus(s, {}), std::nullopt);
  Set(counters[1].name, "accepted");
  EXPECT_EQ(ReasonOf(CheckNodeStatus(s, {})), RejectReason::kDuplicateEntry);
  Set(counters[1].name, "rejected");
  SetRawEnum(s.state, 17);
  EXPECT_EQ(ReasonOf(CheckNodeStatus(s, {})), RejectReason::kOutOfRange);
}

TEST(SequenceTrackerTest, StaleSeqAndBackwardStampPerRobot) {
  SequenceTracker tracker(2);
  EXPECT_EQ(tracker.Check("a", 1, 1.0), std::nullopt);
  tracker.Accept("a", 1, 1.0);
  EXPECT_EQ(ReasonOf(tracker.Check("a", 1, 2.0)), RejectReason::kStaleSeq);  // duplicate
  EXPECT_EQ(ReasonOf(tracker.Check("a", 0, 2.0)), RejectReason::kStaleSeq);  // backwards
  EXPECT_EQ(ReasonOf(tracker.Check("a", 2, 0.5)), RejectReason::kStampBackwards);
  EXPECT_EQ(tracker.Check("a", 5, 1.0), std::nullopt);  // gaps and equal stamps are fine
  // Robots are independent.
  EXPECT_EQ(tracker.Check("b", 1, 0.0), std::nullopt);
  tracker.Accept("b", 1, 0.0);
  // Beyond the source limit.
  EXPECT_EQ(ReasonOf(tracker.Check("c", 1, 0.0)), RejectReason::kOutOfRange);
  EXPECT_EQ(tracker.last_seq("a"), 1u);
  EXPECT_EQ(tracker.last_seq("c"), std::nullopt);
}

TEST(RejectReasonTest, NamesAreDistinct) {
  std::set<std::string> names;
  for (size_t i = 0; i < kNumRejectReasons; ++i) {
    names.insert(RejectReasonName(static_cast<RejectReason>(i)));
  }
  EXPECT_EQ(names.size(), kNumRejectReasons);
  EXPECT_EQ(names.count("unknown"), 0u);
}

}  // namespace
}  // namespace tagfleet::transport
