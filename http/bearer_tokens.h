#ifndef TAGFLEET_HTTP_BEARER_TOKENS_H_
#define TAGFLEET_HTTP_BEARER_TOKENS_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace tagfleet::http {

// The callers an HTTP API accepts: one `NAME TOKEN` per line of a token file (docs/http.md,
// "Authentication"). NAME is a caller id ([A-Za-z0-9_.-]{1,64}) for the logs; TOKEN 16 to 256
// visible ASCII characters. Blank lines and lines starting with '#' are skipped.
class BearerTokens {
 public:
  static constexpr size_t kMinTokenChars = 16;
  static constexpr size_t kMaxTokenChars = 256;

  // kInvalidArgument naming `source` and the line (never the token) for a malformed line, a
  // short or long token, a repeated name or token, or no token at all.
  [[nodiscard]] static StatusOr<BearerTokens> Parse(std::string_view text, std::string_view source);
  // kNotFound / kInvalidArgument as Parse.
  [[nodiscard]] static StatusOr<BearerTokens> ReadFile(const std::string& path);

  // The caller's name if `authorization` (an Authorization header) is "Bearer TOKEN" with a known
  // TOKEN. Every known token is compared in full whatever the header holds, so the time taken
  // says nothing about how much of a token was right.
  std::optional<std::string> Authenticate(std::string_view authorization) const;

  size_t size() const { return callers_.size(); }

 private:
  struct Caller {
    std::string name;
    std::string token;
  };
  std::vector<Caller> callers_;
};

}  // namespace tagfleet::http

#endif  // TAGFLEET_HTTP_BEARER_TOKENS_H_
