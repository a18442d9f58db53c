#include "common/crc32c.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace tagfleet {
namespace {

// Check values from RFC 3720 (iSCSI), appendix B.4, and the common "123456789" check.
TEST(Crc32cTest, MatchesPublishedCheckValues) {
  EXPECT_EQ(Crc32c(std::string_view("123456789")), 0xE3069283u);
  std::string zeros(32, '\0');
  EXPECT_EQ(Crc32c(zeros), 0x8A9136AAu);
  std::string ones(32, '\xFF');
  EXPECT_EQ(Crc32c(ones), 0x62A8AB43u);
  std::string ascending(32, '\0');
  for (int i = 0; i < 32; ++i) ascending[i] = static_cast<char>(i);
  EXPECT_EQ(Crc32c(ascending), 0x46DD794Eu);
  EXPECT_EQ(Crc32c(std::string_view()), 0u);
}

TEST(Crc32cTest, ExtendEqualsWholeAndPortableEqualsHardware) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string s(rng() % 300, '\0');
    for (auto& c : s) c = static_cast<char>(rng());
    const size_t cut = s.empty() ? 0 : rng() % s.size();
    const uint32_t whole = Crc32c(s);
    EXPECT_EQ(Crc32cExtend(Crc32c(s.data(), cut), s.data() + cut, s.size() - cut), whole);
    EXPECT_EQ(Crc32cPortable(0, s.data(), s.size()), whole);
  }
}

TEST(Crc32cTest, DetectsEverySingleBitFlip) {
  std::string s = "tagfleet record payload";
  const uint32_t good = Crc32c(s);
  for (size_t i = 0; i < s.size() * 8; ++i) {
    std::string t = s;
    t[i / 8] = static_cast<char>(t[i / 8] ^ (1 << (i % 8)));
    EXPECT_NE(Crc32c(t), good) << "bit " << i;
  }
}

}  // namespace
}  // namespace tagfleet
