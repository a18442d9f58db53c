// TagChange on the wire: conversions both ways, the receiver's checks, and the change fields of
// inventory requests and replies.
#include "transport/tag_change_conversions.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "transport/validation.h"

namespace tagfleet::transport {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kEpc = "3034F87DE40000000000000A";

TagChangeMsg Moved() {
  TagChangeMsg m;
  m.seq = 7;
  m.epc = *slam::Epc::Parse(kEpc);
  m.kind = slam::TagChangeKind::kMoved;
  m.detected_s = 1200.5;
  m.change_s = 1100.25;
  m.old_x_m = 1.5;
  m.old_y_m = -2.0;
  m.new_x_m = 10.0;
  m.new_y_m = 4.25;
  m.map_version = 12;
  return m;
}

tagfleet_wire_TagChange WireOf(const TagChangeMsg& m) {
  TagChangeWire wire;
  EXPECT_TRUE(ToWire(m, &wire).ok());
  return wire.sample;
}

template <typename E>
void SetRawEnum(E& field, std::underlying_type_t<E> value) {
  std::memcpy(&field, &value, sizeof value);
}

std::optional<RejectReason> ReasonOf(const tagfleet_wire_TagChange& s) {
  const CheckResult r = CheckTagChange(s, {});
  if (!r) return std::nullopt;
  return r->reason;
}

TEST(TagChangeConversionsTest, EveryKindRoundTrips) {
  for (slam::TagChangeKind kind : slam::kTagChangeKinds) {
    TagChangeMsg m = Moved();
    m.kind = kind;
    if (!slam::HasOldPosition(kind)) m.old_x_m = m.old_y_m = 0.0;
    if (!slam::HasNewPosition(kind)) m.new_x_m = m.new_y_m = 0.0;
    const tagfleet_wire_TagChange s = WireOf(m);
    EXPECT_EQ(CheckTagChange(s, {}), std::nullopt) << slam::TagChangeKindName(kind);
    EXPECT_EQ(static_cast<int>(s.kind), static_cast<int>(kind));
    EXPECT_STREQ(s.epc, kEpc);
    StatusOr<TagChangeMsg> back = FromWire(s);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(*back, m) << slam::TagChangeKindName(kind);
  }
}

TEST(TagChangeConversionsTest, APositionTheKindDoesNotCarryTravelsAndArrivesAsZero) {
  TagChangeMsg appeared = Moved();
  appeared.kind = slam::TagChangeKind::kAppeared;  // Old position left in: not sent.
  tagfleet_wire_TagChange s = WireOf(appeared);
  EXPECT_EQ(s.old_x_m, 0.0);
  EXPECT_EQ(s.old_y_m, 0.0);
  EXPECT_EQ(s.new_x_m, 10.0);

  s.old_x_m = 3.0;  // A sender that fills it anyway: ignored on receipt.
  s.kind = tagfleet_wire_CHANGE_APPEARED;
  StatusOr<TagChangeMsg> back = FromWire(s);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->old_x_m, 0.0);
  EXPECT_EQ(back->new_y_m, 4.25);

  TagChangeMsg missing = Moved();
  missing.kind = slam::TagChangeKind::kMissing;
  const tagfleet_wire_TagChange m = WireOf(missing);
  EXPECT_EQ(m.old_x_m, 1.5);
  EXPECT_EQ(m.new_x_m, 0.0);
  EXPECT_EQ(m.new_y_m, 0.0);
}

TEST(TagChangeValidationTest, RefusesWhatAReceiverMustNotTake) {
  const tagfleet_wire_TagChange good = WireOf(Moved());
  ASSERT_EQ(ReasonOf(good), std::nullopt);
  auto with = [&](auto&& edit) {
    tagfleet_wire_TagChange s = good;
    edit(s);
    return ReasonOf(s);
  };
  EXPECT_EQ(with([](auto& s) { std::strcpy(s.epc, "3034F87DE40000000000000"); }),
            RejectReason::kMalformedEpc);
  EXPECT_EQ(with([](auto& s) { std::strcpy(s.epc, "3034F87DE40000000000000G"); }),
            RejectReason::kMalformedEpc);
  EXPECT_EQ(with([](auto& s) { SetRawEnum(s.kind, 3); }), RejectReason::kOutOfRange);
  EXPECT_EQ(with([](auto& s) { SetRawEnum(s.kind, -1); }), RejectReason::kOutOfRange);
  EXPECT_EQ(with([](auto& s) { s.seq = 0; }), RejectReason::kOutOfRange);
  EXPECT_EQ(with([](auto& s) { s.detected_s = kNaN; }), RejectReason::kNonFinite);
  EXPECT_EQ(with([](auto& s) { s.change_s = kInf; }), RejectReason::kNonFinite);
  EXPECT_EQ(with([](auto& s) { s.detected_s = -1.0; }), RejectReason::kOutOfRange);
  EXPECT_EQ(with([](auto& s) { s.change_s = -0.5; }), RejectReason::kOutOfRange);
  EXPECT_EQ(with([](auto& s) { s.old_x_m = kNaN; }), RejectReason::kNonFinite);
  EXPECT_EQ(with([](auto& s) { s.new_y_m = -kInf; }), RejectReason::kNonFinite);
  EXPECT_EQ(with([](auto& s) { s.new_x_m = 2.0e6; }), RejectReason::kOutOfRange);
  // Not carried, but still a number on the wire: a non-finite one is garbage all the same.
  EXPECT_EQ(with([](auto& s) {
              s.kind = tagfleet_wire_CHANGE_APPEARED;
              s.old_y_m = kNaN;
            }),
            RejectReason::kNonFinite);
}

TEST(TagChangeConversionsTest, FromWireFailsCleanlyOnAnUncheckedSample) {
  tagfleet_wire_TagChange s = WireOf(Moved());
  SetRawEnum(s.kind, 9);
  EXPECT_FALSE(FromWire(s).ok());
  s = WireOf(Moved());
  std::strcpy(s.epc, "not an epc");
  EXPECT_FALSE(FromWire(s).ok());
}

TEST(TagChangeConversionsTest, ChangesQueryRoundTripsAndIsChecked) {
  InventoryRequestMsg q;
  q.client_id = "cli";
  q.request_id = 5;
  q.kind = QueryKind::kChanges;
  q.limit = 50;
  q.since_s = 1000.0;
  q.change_kind_mask = TagChangeKindBit(slam::TagChangeKind::kMissing) |
                       TagChangeKindBit(slam::TagChangeKind::kMoved);
  q.after_seq = 41;
  InventoryRequestWire wire;
  ASSERT_TRUE(ToWire(q, &wire).ok());
  EXPECT_EQ(wire.sample.kind, tagfleet_wire_QUERY_CHANGES);
  EXPECT_EQ(CheckInventoryRequest(wire.sample, {}), std::nullopt);
  StatusOr<InventoryRequestMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, q);

  tagfleet_wire_InventoryRequest bad = wire.sample;
  bad.change_kind_mask = 1u << 3;
  ASSERT_TRUE(CheckInventoryRequest(bad, {}).has_value());
  EXPECT_EQ(CheckInventoryRequest(bad, {})->reason, RejectReason::kOutOfRange);
  bad = wire.sample;
  bad.since_s = -1.0;
  EXPECT_EQ(CheckInventoryRequest(bad, {})->reason, RejectReason::kOutOfRange);
  bad = wire.sample;
  bad.since_s = kNaN;
  EXPECT_EQ(CheckInventoryRequest(bad, {})->reason, RejectReason::kNonFinite);
  SetRawEnum(bad.kind, tagfleet_wire_QUERY_CHANGES + 1);
  bad.since_s = 0.0;
  EXPECT_EQ(CheckInventoryRequest(bad, {})->reason, RejectReason::kOutOfRange);
}

TEST(TagChangeConversionsTest, ReplyCarriesChangesAndChecksEach) {
  InventoryReplyMsg r;
  r.client_id = "cli";
  r.request_id = 5;
  r.map_version = 12;
  r.changes = {Moved(), Moved()};
  r.changes[1].seq = 8;
  r.changes[1].kind = slam::TagChangeKind::kMissing;
  r.changes[1].new_x_m = r.changes[1].new_y_m = 0.0;
  InventoryReplyWire wire;
  ASSERT_TRUE(ToWire(r, &wire).ok());
  ASSERT_EQ(wire.sample.changes._length, 2u);
  EXPECT_EQ(CheckInventoryReply(wire.sample, {}), std::nullopt);
  StatusOr<InventoryReplyMsg> back = FromWire(wire.sample);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, r);

  wire.changes[1].seq = 0;
  const CheckResult bad = CheckInventoryReply(wire.sample, {});
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->reason, RejectReason::kOutOfRange);
  EXPECT_NE(bad->detail.find("change 1"), std::string::npos) << bad->detail;
  ValidationLimits tight;
  tight.max_query_results = 1;
  wire.changes[1].seq = 8;
  EXPECT_EQ(CheckInventoryReply(wire.sample, tight)->reason, RejectReason::kOversizedList);
}

}  // namespace
}  // namespace tagfleet::transport
