#include "slam/core/tag_state.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace tagfleet::slam {
namespace {

TEST(TagStateTest, EveryStateHasItsOwnNameThatParsesBack) {
  std::set<std::string> names;
  for (TagState s : kTagStates) {
    names.insert(TagStateName(s));
    EXPECT_EQ(ParseTagState(TagStateName(s)), s) << TagStateName(s);
  }
  EXPECT_EQ(names.size(), kTagStates.size());
  EXPECT_EQ(TagStateNames(), "present, moved, missing or unplaced");
}

TEST(TagStateTest, OnlyTheExactNamesParse) {
  for (const char* bad : {"", "Present", "UNPLACED", " present", "gone", "present,moved"}) {
    EXPECT_EQ(ParseTagState(bad), std::nullopt) << bad;
  }
}

TEST(TagStateTest, BitsCoverExactlyTheStates) {
  uint32_t all = 0;
  for (TagState s : kTagStates) {
    EXPECT_EQ(all & TagStateBit(s), 0u);
    all |= TagStateBit(s);
  }
  EXPECT_EQ(all, kAllTagStatesMask);
  EXPECT_EQ(TagStateBit(TagState::kPresent), 1u);
}

}  // namespace
}  // namespace tagfleet::slam
