#include "common/identifier.h"

#include <gtest/gtest.h>

#include <string>

namespace tagfleet {
namespace {

TEST(IdentifierTest, OneSyntaxWithALimitPerKind) {
  for (IdKind kind : {IdKind::kRobot, IdKind::kClient, IdKind::kNode, IdKind::kAntenna}) {
    const size_t n = MaxIdLength(kind);
    EXPECT_TRUE(IsValidId(std::string(n, 'a'), kind)) << IdKindName(kind);
    EXPECT_FALSE(IsValidId(std::string(n + 1, 'a'), kind)) << IdKindName(kind);
    EXPECT_FALSE(IsValidId("", kind));
  }
  EXPECT_TRUE(IsValidId("robot_1.left-A", IdKind::kRobot));
  for (const char* bad : {"a b", "a,b", "a/b", "é", "a\"b", "a\n"})
    EXPECT_FALSE(IsValidId(bad, IdKind::kRobot)) << bad;
  EXPECT_EQ(MaxIdLength(IdKind::kAntenna), 32u);
  EXPECT_EQ(MaxIdLength(IdKind::kRobot), 64u);
}

TEST(IdentifierTest, CheckNamesTheKindAndTheRule) {
  EXPECT_TRUE(CheckId("left", IdKind::kAntenna).ok());
  const Status s = CheckId(std::string(40, 'a'), IdKind::kAntenna);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("antenna name"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("{1,32}"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("40 characters"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace tagfleet
