#include "http/bearer_tokens.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace tagfleet::http {
namespace {

using ::testing::HasSubstr;

TEST(BearerTokensTest, AcceptsKnownTokensOnly) {
  const auto tokens = BearerTokens::Parse(
      "# callers\n\nops   0123456789abcdef\r\n  dash\tZYXWVUTSRQPONMLKJI  \n", "tokens.txt");
  ASSERT_TRUE(tokens.ok()) << tokens.status().ToString();
  EXPECT_EQ(tokens->size(), 2u);
  EXPECT_EQ(tokens->Authenticate("Bearer 0123456789abcdef"), "ops");
  EXPECT_EQ(tokens->Authenticate("Bearer ZYXWVUTSRQPONMLKJI"), "dash");
  EXPECT_EQ(tokens->Authenticate("Bearer 0123456789abcdeF"), std::nullopt);
  EXPECT_EQ(tokens->Authenticate("Bearer 0123456789abcde"), std::nullopt);
  EXPECT_EQ(tokens->Authenticate("Bearer 0123456789abcdef0"), std::nullopt);
  EXPECT_EQ(tokens->Authenticate("bearer 0123456789abcdef"), std::nullopt);
  EXPECT_EQ(tokens->Authenticate("0123456789abcdef"), std::nullopt);
  EXPECT_EQ(tokens->Authenticate("Bearer "), std::nullopt);
  EXPECT_EQ(tokens->Authenticate(""), std::nullopt);
}

TEST(BearerTokensTest, RefusesMalformedFilesWithoutQuotingTokens) {
  const auto error = [](const std::string& text) {
    const auto t = BearerTokens::Parse(text, "f");
    EXPECT_FALSE(t.ok()) << text;
    return t.ok() ? std::string() : t.status().message();
  };
  EXPECT_THAT(error("ops\n"), HasSubstr("f:1: expected 'NAME TOKEN'"));
  EXPECT_THAT(error("# only a comment\n"), HasSubstr("f: no tokens"));
  EXPECT_THAT(error("ops short\n"), HasSubstr("f:1: token of 'ops' has 5 characters; give 16"));
  EXPECT_THAT(error("ops " + std::string(257, 'a') + "\n"), HasSubstr("257 characters"));
  EXPECT_THAT(error("bad/name 0123456789abcdef\n"), HasSubstr("f:1: caller name"));
  EXPECT_THAT(error("a 0123456789abcdef\na 0123456789abcdeX\n"),
              HasSubstr("f:2: caller 'a' appears twice"));
  EXPECT_THAT(error("a 0123456789abcdef\nb 0123456789abcdef\n"),
              HasSubstr("f:2: 'b' has the same token as 'a'"));
  EXPECT_THAT(error("a 0123456789ab cdef\n"), HasSubstr("not visible ASCII"));
  const std::string message = error("ops secretsecret!\x01\n");
  EXPECT_THAT(message, ::testing::Not(HasSubstr("secretsecret")));
}

TEST(BearerTokensTest, ReadFileNamesAMissingFile) {
  const auto t = BearerTokens::ReadFile("/nonexistent/tokens");
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr("/nonexistent/tokens"));
}

}  // namespace
}  // namespace tagfleet::http
