#include "slam/core/tag_change.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace tagfleet::slam {
namespace {

TEST(TagChangeTest, EveryKindHasItsOwnNameThatParsesBack) {
  std::set<std::string> names;
  for (TagChangeKind k : kTagChangeKinds) {
    names.insert(TagChangeKindName(k));
    EXPECT_EQ(ParseTagChangeKind(TagChangeKindName(k)), k) << TagChangeKindName(k);
  }
  EXPECT_EQ(names.size(), kTagChangeKinds.size());
  EXPECT_EQ(TagChangeKindNames(), "moved, appeared or missing");
}

TEST(TagChangeTest, OnlyTheExactNamesParse) {
  for (const char* bad : {"", "Moved", "MISSING", " appeared", "removed", "moved,missing"}) {
    EXPECT_EQ(ParseTagChangeKind(bad), std::nullopt) << bad;
  }
}

TEST(TagChangeTest, PositionsFollowTheKind) {
  EXPECT_TRUE(HasOldPosition(TagChangeKind::kMoved));
  EXPECT_TRUE(HasNewPosition(TagChangeKind::kMoved));
  EXPECT_FALSE(HasOldPosition(TagChangeKind::kAppeared));
  EXPECT_TRUE(HasNewPosition(TagChangeKind::kAppeared));
  EXPECT_TRUE(HasOldPosition(TagChangeKind::kMissing));
  EXPECT_FALSE(HasNewPosition(TagChangeKind::kMissing));
}

}  // namespace
}  // namespace tagfleet::slam
