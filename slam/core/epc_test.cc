#include "slam/core/epc.h"

#include <gtest/gtest.h>

#include "slam/core/tag_dictionary.h"

namespace tagfleet::slam {
namespace {

TEST(EpcTest, ParsesEitherCaseToCanonicalUpperCase) {
  auto lower = Epc::Parse("e2003412b802011526300a1b");
  auto upper = Epc::Parse("E2003412B802011526300A1B");
  ASSERT_TRUE(lower.has_value());
  ASSERT_TRUE(upper.has_value());
  EXPECT_EQ(*lower, *upper);
  EXPECT_EQ(lower->ToString(), "E2003412B802011526300A1B");
  EXPECT_EQ(lower->bytes()[0], 0xE2);
  EXPECT_EQ(lower->bytes()[11], 0x1B);
}

TEST(EpcTest, RejectsWrongLengthAndNonHex) {
  EXPECT_FALSE(Epc::Parse("").has_value());
  EXPECT_FALSE(Epc::Parse("E2003412B802011526300A1").has_value());    // 23 digits
  EXPECT_FALSE(Epc::Parse("E2003412B802011526300A1B0").has_value());  // 25 digits
  EXPECT_FALSE(Epc::Parse("G2003412B802011526300A1B").has_value());
  EXPECT_FALSE(Epc::Parse("E2003412B8020115 6300A1B").has_value());
  EXPECT_FALSE(Epc::Parse("0xE2003412B802011526300A").has_value());
}

TEST(TagDictionaryTest, DenseIndicesInOrderOfFirstAppearance) {
  TagDictionary dict;
  const Epc a = *Epc::Parse("000000000000000000000001");
  const Epc b = *Epc::Parse("000000000000000000000002");
  EXPECT_EQ(dict.Intern(b), 0u);
  EXPECT_EQ(dict.Intern(a), 1u);
  EXPECT_EQ(dict.Intern(b), 0u);
  EXPECT_EQ(dict.size(), 2u);
  EXPECT_EQ(dict.epc(1), a);
  EXPECT_EQ(dict.Find(a), 1u);
  EXPECT_FALSE(dict.Find(*Epc::Parse("000000000000000000000003")).has_value());
}

}  // namespace
}  // namespace tagfleet::slam
