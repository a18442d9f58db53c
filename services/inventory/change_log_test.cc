// The change log (dedup by seq, bound, filters) and the changes query's validation and answer.
#include "services/inventory/change_log.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "services/inventory/change_query.h"

namespace tagfleet::inventory {
namespace {

using slam::TagChangeKind;
using ::testing::HasSubstr;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagChangeKindBit;
using transport::TagChangeMsg;

TagChangeMsg Change(uint64_t seq, TagChangeKind kind = TagChangeKind::kMoved,
                    double detected_s = 0.0) {
  TagChangeMsg c;
  c.seq = seq;
  c.epc = *slam::Epc::Parse(fmt::format("E2801160600002{:010X}", seq));
  c.kind = kind;
  c.detected_s = detected_s == 0.0 ? 10.0 * static_cast<double>(seq) : detected_s;
  c.change_s = c.detected_s - 1.0;
  c.old_x_m = slam::HasOldPosition(kind) ? 1.0 : 0.0;
  c.new_x_m = slam::HasNewPosition(kind) ? 2.0 : 0.0;
  c.map_version = 3;
  return c;
}

std::vector<uint64_t> Seqs(const std::vector<TagChangeMsg>& changes) {
  std::vector<uint64_t> out;
  for (const TagChangeMsg& c : changes) out.push_back(c.seq);
  return out;
}

InventoryRequestMsg ChangesQuery(double since_s = 0.0, uint32_t mask = 0, uint32_t limit = 100) {
  InventoryRequestMsg q;
  q.kind = QueryKind::kChanges;
  q.since_s = since_s;
  q.change_kind_mask = mask;
  q.limit = limit;
  return q;
}

TEST(ChangeLogTest, ARedeliveredHistoryIsNotDoubled) {
  ChangeLog log;
  for (uint64_t s = 1; s <= 5; ++s) EXPECT_EQ(log.Add(Change(s)), ChangeLog::AddResult::kAdded);
  // The writer's history again (a reconnect), in the same and in another order.
  for (uint64_t s = 1; s <= 5; ++s) EXPECT_EQ(log.Add(Change(s)), ChangeLog::AddResult::kDuplicate);
  for (uint64_t s = 5; s >= 1; --s) EXPECT_EQ(log.Add(Change(s)), ChangeLog::AddResult::kDuplicate);
  EXPECT_EQ(log.size(), 5u);
  EXPECT_EQ(Seqs(log.Select({}, nullptr)), (std::vector<uint64_t>{1, 2, 3, 4, 5}));
}

TEST(ChangeLogTest, AMapperRestartDetectingTheSameChangesReplacesThemInPlace) {
  ChangeLog log;
  for (uint64_t s = 1; s <= 3; ++s) ASSERT_EQ(log.Add(Change(s)), ChangeLog::AddResult::kAdded);
  // The restarted mapper re-estimates positions and counts graph versions anew.
  TagChangeMsg again = Change(2);
  again.new_x_m = 2.25;
  again.map_version = 1;
  EXPECT_EQ(log.Add(again), ChangeLog::AddResult::kReplaced);
  EXPECT_EQ(log.size(), 3u);
  const std::vector<TagChangeMsg> all = log.Select({}, nullptr);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1], again);
  EXPECT_EQ(log.map_version(), 3u);  // That of the newest seq.
  EXPECT_EQ(log.Add(Change(4)), ChangeLog::AddResult::kAdded);
  EXPECT_EQ(log.size(), 4u);
}

TEST(ChangeLogTest, KeepsTheNewestWithinItsBound) {
  ChangeLog log(4);
  for (uint64_t s = 1; s <= 10; ++s) log.Add(Change(s));
  EXPECT_EQ(log.size(), 4u);
  EXPECT_EQ(log.evicted(), 6u);
  EXPECT_EQ(Seqs(log.Select({}, nullptr)), (std::vector<uint64_t>{7, 8, 9, 10}));
  // A re-delivered old change does not push out a newer one.
  EXPECT_EQ(log.Add(Change(3)), ChangeLog::AddResult::kTooOld);
  EXPECT_EQ(Seqs(log.Select({}, nullptr)), (std::vector<uint64_t>{7, 8, 9, 10}));
  // Out of order within the bound: seq order all the same.
  ChangeLog unordered(100);
  for (uint64_t s : {5u, 2u, 9u, 1u}) unordered.Add(Change(s));
  EXPECT_EQ(Seqs(unordered.Select({}, nullptr)), (std::vector<uint64_t>{1, 2, 5, 9}));
}

TEST(ChangeLogTest, SelectsBySinceKindAndCursorAndCountsBeyondTheLimit) {
  ChangeLog log;
  // seq s detected at 10 s, of kind s % 3.
  for (uint64_t s = 1; s <= 12; ++s) log.Add(Change(s, slam::kTagChangeKinds[s % 3]));
  size_t matched = 0;
  EXPECT_EQ(Seqs(log.Select({.since_s = 60.0}, &matched)),
            (std::vector<uint64_t>{6, 7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(matched, 7u);
  EXPECT_EQ(
      Seqs(log.Select({.since_s = 60.0, .kind_mask = TagChangeKindBit(TagChangeKind::kMissing)},
                      &matched)),
      (std::vector<uint64_t>{8, 11}));
  EXPECT_EQ(matched, 2u);
  EXPECT_EQ(Seqs(log.Select({.kind_mask = TagChangeKindBit(TagChangeKind::kMoved) |
                                          TagChangeKindBit(TagChangeKind::kAppeared),
                             .limit = 3},
                            &matched)),
            (std::vector<uint64_t>{1, 3, 4}));
  EXPECT_EQ(matched, 8u);
  EXPECT_EQ(Seqs(log.Select({.after_seq = 4, .limit = 3}, &matched)),
            (std::vector<uint64_t>{5, 6, 7}));
  EXPECT_EQ(matched, 8u);
  EXPECT_TRUE(log.Select({.since_s = 1e9}, &matched).empty());
  EXPECT_EQ(matched, 0u);
}

TEST(ChangeQueryTest, KindFilterSyntaxAndMessages) {
  EXPECT_EQ(*ParseChangeKindFilter("missing"), TagChangeKindBit(TagChangeKind::kMissing));
  EXPECT_EQ(*ParseChangeKindFilter("missing,moved,appeared"), transport::AllTagChangeKindsMask());
  EXPECT_EQ(ChangeKindFilterText(*ParseChangeKindFilter("missing,moved")), "moved,missing");
  EXPECT_EQ(ChangeKindFilterText(0), "");
  const StatusOr<uint32_t> bad = ParseChangeKindFilter("moved,gone");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "change kind filter 'moved,gone': 'gone' is not a change kind; give one or more of "
            "moved, appeared or missing separated by commas");
  EXPECT_THAT(ParseChangeKindFilter("").status().message(), HasSubstr("an empty name"));
  EXPECT_FALSE(ParseChangeKindFilter("Moved").ok());  // Names are exact.
  EXPECT_FALSE(ParseChangeKindFilter("moved ,missing").ok());
}

TEST(ChangeQueryTest, ValidationNamesTheFieldAndTheRule) {
  EXPECT_TRUE(ValidateRequest(ChangesQuery()).ok());
  EXPECT_EQ(ValidateRequest(ChangesQuery(-1.0)).message(),
            "changes: since -1 s is negative; give a fleet-clock time of 0 s or more");
  EXPECT_THAT(ValidateRequest(ChangesQuery(std::nan(""))).message(),
              HasSubstr("is not a finite number"));
  EXPECT_THAT(ValidateRequest(ChangesQuery(0.0, 1u << 5)).message(),
              HasSubstr("names an unknown kind"));
  EXPECT_EQ(ValidateRequest(ChangesQuery(0.0, 0, 0)).message(),
            "changes: result limit 0 is not in 1..10000");
  InventoryRequestMsg with_state = ChangesQuery();
  with_state.state_mask = 1;
  EXPECT_THAT(ValidateRequest(with_state).message(), HasSubstr("filter changes by kind"));
}

TEST(ChangeQueryTest, AnswersInSeqOrderAndSaysWhereToContinue) {
  ChangeLog log;
  EXPECT_EQ(AnswerChanges(log, ChangesQuery(), {}).status, ReplyStatus::kOk);  // Empty: none yet.
  EXPECT_TRUE(AnswerChanges(log, ChangesQuery(), {}).changes.empty());
  for (uint64_t s = 1; s <= 6; ++s) log.Add(Change(s));
  InventoryRequestMsg q = ChangesQuery(20.0, 0, 2);
  q.client_id = "c";
  q.request_id = 9;
  size_t matched = 0;
  const transport::InventoryReplyMsg r = AnswerChanges(log, q, {}, &matched);
  EXPECT_EQ(r.status, ReplyStatus::kOk);
  EXPECT_EQ(r.client_id, "c");
  EXPECT_EQ(r.request_id, 9u);
  EXPECT_EQ(r.map_version, 3u);
  EXPECT_EQ(Seqs(r.changes), (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(matched, 5u);
  EXPECT_EQ(
      r.message,
      "5 changes matched; the 2 earliest by seq are returned (limit 2); continue after seq 3");
  q.after_seq = 3;
  const transport::InventoryReplyMsg next = AnswerChanges(log, q, {});
  EXPECT_EQ(Seqs(next.changes), (std::vector<uint64_t>{4, 5}));
  q.after_seq = 5;
  const transport::InventoryReplyMsg last = AnswerChanges(log, q, {});
  EXPECT_EQ(Seqs(last.changes), (std::vector<uint64_t>{6}));
  EXPECT_EQ(last.message, "");
  EXPECT_EQ(AnswerChanges(log, ChangesQuery(-3.0), {}).status, ReplyStatus::kInvalidArgument);
}

}  // namespace
}  // namespace tagfleet::inventory
