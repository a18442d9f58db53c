#include "services/mapper/tag_change_feed.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <vector>

namespace tagfleet::mapper {
namespace {

using slam::TagChange;
using slam::TagChangeKind;

slam::Epc EpcOf(int i) { return *slam::Epc::Parse(fmt::format("E2801160600002000000{:04X}", i)); }

class TagChangeFeedTest : public ::testing::Test {
 protected:
  TagChangeFeedTest() {
    for (int i = 0; i < 4; ++i) tags_.Intern(EpcOf(i));
    // seq = position + 1, as TagMap keeps it.
    log_ = {
        {.seq = 1,
         .tag = 0,
         .kind = TagChangeKind::kMissing,
         .detected_s = 10.0,
         .change_s = 8.0,
         .old_x_m = 1.0,
         .old_y_m = 2.0,
         .new_x_m = 5.0,
         .new_y_m = 6.0},
        {.seq = 2,
         .tag = 1,
         .kind = TagChangeKind::kAppeared,
         .detected_s = 11.0,
         .change_s = 9.0,
         .old_x_m = 7.0,
         .old_y_m = 7.0,
         .new_x_m = 3.0,
         .new_y_m = 4.0},
        {.seq = 3,
         .tag = 2,
         .kind = TagChangeKind::kMoved,
         .detected_s = 12.0,
         .change_s = 12.0,
         .old_x_m = 1.0,
         .old_y_m = 1.0,
         .new_x_m = 9.0,
         .new_y_m = 9.5},
    };
  }
  slam::TagDictionary tags_;
  std::vector<TagChange> log_;
};

TEST_F(TagChangeFeedTest, AnEmptyLogHasNothingToPublish) {
  EXPECT_TRUE(UnpublishedChanges({}, 0, tags_, 1).empty());
  EXPECT_TRUE(UnpublishedChanges({}, 5, tags_, 1).empty());
}

TEST_F(TagChangeFeedTest, EverythingAfterTheLastPublishedSeqAndNothingBefore) {
  const auto all = UnpublishedChanges(log_, 0, tags_, 7);
  ASSERT_EQ(all.size(), 3u);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].seq, i + 1);
    EXPECT_EQ(all[i].epc, EpcOf(static_cast<int>(i)));
    EXPECT_EQ(all[i].kind, log_[i].kind);
    EXPECT_EQ(all[i].detected_s, log_[i].detected_s);
    EXPECT_EQ(all[i].change_s, log_[i].change_s);
    EXPECT_EQ(all[i].map_version, 7u);
  }
  const auto after_one = UnpublishedChanges(log_, 1, tags_, 7);
  ASSERT_EQ(after_one.size(), 2u);
  EXPECT_EQ(after_one[0].seq, 2u);
  EXPECT_TRUE(UnpublishedChanges(log_, 3, tags_, 7).empty());
  EXPECT_TRUE(UnpublishedChanges(log_, 99, tags_, 7).empty());

  // A later round: the log grew by one, only that one is new.
  log_.push_back({.seq = 4,
                  .tag = 3,
                  .kind = TagChangeKind::kMissing,
                  .detected_s = 20.0,
                  .change_s = 15.0,
                  .old_x_m = 2.0,
                  .old_y_m = 3.0});
  const auto next = UnpublishedChanges(log_, 3, tags_, 8);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].seq, 4u);
  EXPECT_EQ(next[0].epc, EpcOf(3));
  EXPECT_EQ(next[0].map_version, 8u);
}

TEST_F(TagChangeFeedTest, OnlyThePositionsTheKindCarries) {
  const auto all = UnpublishedChanges(log_, 0, tags_, 1);
  ASSERT_EQ(all.size(), 3u);
  // missing: old only
  EXPECT_EQ(all[0].old_x_m, 1.0);
  EXPECT_EQ(all[0].old_y_m, 2.0);
  EXPECT_EQ(all[0].new_x_m, 0.0);
  EXPECT_EQ(all[0].new_y_m, 0.0);
  // appeared: new only
  EXPECT_EQ(all[1].old_x_m, 0.0);
  EXPECT_EQ(all[1].old_y_m, 0.0);
  EXPECT_EQ(all[1].new_x_m, 3.0);
  EXPECT_EQ(all[1].new_y_m, 4.0);
  // moved: both
  EXPECT_EQ(all[2].old_x_m, 1.0);
  EXPECT_EQ(all[2].new_y_m, 9.5);
}

TEST_F(TagChangeFeedTest, StopsBeforeATagTheDictionaryDoesNotHoldYet) {
  log_[1].tag = 17;
  const auto some = UnpublishedChanges(log_, 0, tags_, 1);
  ASSERT_EQ(some.size(), 1u);
  EXPECT_EQ(some[0].seq, 1u);
  EXPECT_TRUE(UnpublishedChanges(log_, 1, tags_, 1).empty());
}

}  // namespace
}  // namespace tagfleet::mapper
