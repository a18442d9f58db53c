// Peers from before an appended field, at the serialization level: each layout is written as
// XCDR2 (what Cyclone sends for @appendable types) and read back as the other, through Cyclone's
// own stream code, then validated and converted as a subscriber would.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "tagfleet.h"
#include "transport/conversions.h"
#include "transport/validation.h"
#include "wire_before_tag_change.h"
#include "wire_before_tag_state.h"

namespace tagfleet::transport {
namespace {

constexpr uint32_t kXcdr2 = 2;  // CDR_ENC_VERSION_2 (dds/ddsi/q_protocol.h)
constexpr const char* kEpc = "3034F87DE40000000000000A";

// Serializes `in` with the type of `from` and reads the bytes into `out` with the type of `to`.
// `out` is filled with `fill` first: 0xff, so that "left at zero" is a read, unless the reader
// must find empty sequences (null buffers) to fill.
template <typename In, typename Out>
void Reserialize(const In& in, const dds_topic_descriptor_t& from, Out* out,
                 const dds_topic_descriptor_t& to, int fill = 0xff) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, kXcdr2);
  ASSERT_NE(dds_stream_write(&os, reinterpret_cast<const char*>(&in), from.m_ops), nullptr);
  std::vector<unsigned char> bytes(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  std::memset(static_cast<void*>(out), fill, sizeof(Out));
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(bytes.size()), bytes.data(), kXcdr2);
  dds_stream_read(&is, reinterpret_cast<char*>(out), to.m_ops);
  dds_istream_fini(&is);
}

template <size_t N>
void Set(char (&field)[N], const char* text) {
  std::strncpy(field, text, N - 1);
  field[N - 1] = '\0';
}

tagfleet_before_state_wire_TagMapEntry OldEntry() {
  tagfleet_before_state_wire_TagMapEntry s{};
  Set(s.epc, kEpc);
  s.x_m = 4.5;
  s.y_m = -2.0;
  s.cov_xx_m2 = 0.04;
  s.cov_xy_m2 = 0.01;
  s.cov_yy_m2 = 0.09;
  s.n_reads = 12;
  s.last_seen_s = 1700.25;
  Set(s.last_robot, "r2");
  s.map_version = 7;
  return s;
}

TEST(WireCompatibilityTest, TagMapEntryFromAnOlderWriterArrivesPresent) {
  tagfleet_wire_TagMapEntry now{};
  Reserialize(OldEntry(), tagfleet_before_state_wire_TagMapEntry_desc, &now,
              tagfleet_wire_TagMapEntry_desc);
  EXPECT_EQ(CheckTagMapEntry(now, {}), std::nullopt);
  StatusOr<TagMapEntryMsg> msg = FromWire(now);
  ASSERT_TRUE(msg.ok()) << msg.status().ToString();
  EXPECT_EQ(msg->state, slam::TagState::kPresent);
  EXPECT_EQ(msg->epc.ToString(), kEpc);
  EXPECT_EQ(msg->x_m, 4.5);
  EXPECT_EQ(msg->n_reads, 12u);
  EXPECT_EQ(msg->last_robot, "r2");
  EXPECT_EQ(msg->map_version, 7u);
}

TEST(WireCompatibilityTest, OlderReaderTakesATagMapEntryWithAStateAndIgnoresIt) {
  TagMapEntryMsg msg;
  msg.epc = *slam::Epc::Parse(kEpc);
  msg.x_m = 4.5;
  msg.y_m = -2.0;
  msg.cov_xx_m2 = 0.04;
  msg.cov_xy_m2 = 0.01;
  msg.cov_yy_m2 = 0.09;
  msg.n_reads = 12;
  msg.last_seen_s = 1700.25;
  msg.last_robot = "r2";
  msg.map_version = 7;
  msg.state = slam::TagState::kUnplaced;
  TagMapEntryWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  EXPECT_EQ(wire.sample.state, tagfleet_wire_TAG_UNPLACED);
  tagfleet_before_state_wire_TagMapEntry old{};
  Reserialize(wire.sample, tagfleet_wire_TagMapEntry_desc, &old,
              tagfleet_before_state_wire_TagMapEntry_desc);
  const tagfleet_before_state_wire_TagMapEntry expected = OldEntry();
  EXPECT_STREQ(old.epc, expected.epc);
  EXPECT_EQ(old.x_m, expected.x_m);
  EXPECT_EQ(old.y_m, expected.y_m);
  EXPECT_EQ(old.cov_yy_m2, expected.cov_yy_m2);
  EXPECT_EQ(old.n_reads, expected.n_reads);
  EXPECT_EQ(old.last_seen_s, expected.last_seen_s);
  EXPECT_STREQ(old.last_robot, expected.last_robot);
  EXPECT_EQ(old.map_version, expected.map_version);
}

TEST(WireCompatibilityTest, RequestFromAnOlderClientHasNoStateFilter) {
  tagfleet_before_state_wire_InventoryRequest old{};
  Set(old.client_id, "old-cli");
  old.request_id = 3;
  old.kind = tagfleet_before_state_wire_QUERY_BOX;
  old.x1_m = 10.0;
  old.y1_m = 5.0;
  old.limit = 20;
  tagfleet_wire_InventoryRequest now{};
  Reserialize(old, tagfleet_before_state_wire_InventoryRequest_desc, &now,
              tagfleet_wire_InventoryRequest_desc);
  EXPECT_EQ(CheckInventoryRequest(now, {}), std::nullopt);
  StatusOr<InventoryRequestMsg> msg = FromWire(now);
  ASSERT_TRUE(msg.ok()) << msg.status().ToString();
  EXPECT_EQ(msg->kind, QueryKind::kBox);
  EXPECT_EQ(msg->x1_m, 10.0);
  EXPECT_EQ(msg->limit, 20u);
  EXPECT_EQ(msg->state_mask, 0u);
}

TEST(WireCompatibilityTest, OlderServiceReadsAFilteredRequestAsAnUnfilteredOne) {
  InventoryRequestMsg msg;
  msg.client_id = "new-cli";
  msg.request_id = 4;
  msg.kind = QueryKind::kNear;
  msg.x_m = 1.0;
  msg.y_m = 2.0;
  msg.radius_m = 3.0;
  msg.limit = 9;
  msg.state_mask = slam::TagStateBit(slam::TagState::kUnplaced);
  InventoryRequestWire wire;
  ASSERT_TRUE(ToWire(msg, &wire).ok());
  tagfleet_before_state_wire_InventoryRequest old{};
  Reserialize(wire.sample, tagfleet_wire_InventoryRequest_desc, &old,
              tagfleet_before_state_wire_InventoryRequest_desc);
  EXPECT_STREQ(old.client_id, "new-cli");
  EXPECT_EQ(old.kind, tagfleet_before_state_wire_QUERY_NEAR);
  EXPECT_EQ(old.radius_m, 3.0);
  EXPECT_EQ(old.limit, 9u);
}

TEST(WireCompatibilityTest, RequestFromAClientBeforeTheChangesQueryHasNoChangeFields) {
  tagfleet_before_change_wire_InventoryRequest old{};
  Set(old.client_id, "old-cli");
  old.request_id = 6;
  old.kind = tagfleet_before_change_wire_QUERY_NEAR;
  old.radius_m = 2.0;
  old.limit = 5;
  old.state_mask = 1;
  tagfleet_wire_InventoryRequest now{};
  Reserialize(old, tagfleet_before_change_wire_InventoryRequest_desc, &now,
              tagfleet_wire_InventoryRequest_desc);
  EXPECT_EQ(CheckInventoryRequest(now, {}), std::nullopt);
  StatusOr<InventoryRequestMsg> msg = FromWire(now);
  ASSERT_TRUE(msg.ok()) << msg.status().ToString();
  EXPECT_EQ(msg->kind, QueryKind::kNear);
  EXPECT_EQ(msg->state_mask, 1u);
  EXPECT_EQ(msg->since_s, 0.0);
  EXPECT_EQ(msg->change_kind_mask, 0u);
  EXPECT_EQ(msg->after_seq, 0u);
}

TEST(WireCompatibilityTest, ReplyFromAServiceBeforeTheChangesQueryHasNoChanges) {
  tagfleet_before_change_wire_InventoryReply old{};
  Set(old.client_id, "cli");
  old.request_id = 2;
  old.status = tagfleet_before_change_wire_REPLY_OK;
  old.map_version = 4;
  tagfleet_wire_InventoryReply now{};
  Reserialize(old, tagfleet_before_change_wire_InventoryReply_desc, &now,
              tagfleet_wire_InventoryReply_desc, /*fill=*/0);
  EXPECT_EQ(CheckInventoryReply(now, {}), std::nullopt);
  StatusOr<InventoryReplyMsg> msg = FromWire(now);
  ASSERT_TRUE(msg.ok()) << msg.status().ToString();
  EXPECT_EQ(msg->map_version, 4u);
  EXPECT_TRUE(msg->results.empty());
  EXPECT_TRUE(msg->changes.empty());
}

TEST(WireCompatibilityTest, OlderClientReadsAReplyWithChangesAndKeepsItsResults) {
  InventoryReplyMsg reply;
  reply.client_id = "old-cli";
  reply.request_id = 9;
  reply.map_version = 3;
  TagMapEntryMsg entry;
  entry.epc = *slam::Epc::Parse(kEpc);
  entry.x_m = 1.0;
  entry.n_reads = 2;
  entry.last_robot = "r1";
  reply.results.push_back(entry);
  TagChangeMsg change;
  change.seq = 1;
  change.epc = entry.epc;
  change.kind = slam::TagChangeKind::kAppeared;
  change.new_x_m = 1.0;
  reply.changes.push_back(change);
  InventoryReplyWire wire;
  ASSERT_TRUE(ToWire(reply, &wire).ok());
  tagfleet_before_change_wire_InventoryReply old{};
  Reserialize(wire.sample, tagfleet_wire_InventoryReply_desc, &old,
              tagfleet_before_change_wire_InventoryReply_desc, /*fill=*/0);
  EXPECT_STREQ(old.client_id, "old-cli");
  EXPECT_EQ(old.request_id, 9u);
  EXPECT_EQ(old.map_version, 3u);
  ASSERT_EQ(old.results._length, 1u);
  EXPECT_STREQ(old.results._buffer[0].epc, kEpc);
  EXPECT_EQ(old.results._buffer[0].x_m, 1.0);
  dds_free(old.results._buffer);
}

}  // namespace
}  // namespace tagfleet::transport
