#ifndef TAGFLEET_HTTP_ACCESS_POLICY_H_
#define TAGFLEET_HTTP_ACCESS_POLICY_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "http/bearer_tokens.h"
#include "http/rate_limiter.h"
#include "http/server.h"

namespace tagfleet::http {

struct AccessOptions {
  // Callers that must present a token on paths under protected_prefix; nullopt: open to all.
  std::optional<BearerTokens> tokens;
  std::string protected_prefix = "/";
  // The one origin whose browser scripts may call the API (Access-Control-Allow-Origin, and
  // preflight OPTIONS answered); empty: no CORS headers, preflights are not answered.
  std::string cors_origin;
  // Per remote address; nullopt: no limit.
  std::optional<RateLimitOptions> rate_limit;
};

// What every request passes before routing, in this order: the rate limit of its remote address
// (429 rate_limited, Retry-After), CORS preflight (204 when an origin is configured), the bearer
// token (401 unauthenticated, WWW-Authenticate). Refusals carry the JSON error body.
class AccessPolicy {
 public:
  explicit AccessPolicy(AccessOptions options);

  // Sets routes' pre-routing handler; this object must outlive the server's use of it.
  void Install(httplib::Server& routes);

  uint64_t rate_limited() const { return rate_limited_.load(std::memory_order_relaxed); }
  uint64_t unauthenticated() const { return unauthenticated_.load(std::memory_order_relaxed); }
  const AccessOptions& options() const { return options_; }

 private:
  httplib::Server::HandlerResponse Check(const httplib::Request& req, httplib::Response& res);

  AccessOptions options_;
  std::unique_ptr<RateLimiter> limiter_;
  std::atomic<uint64_t> rate_limited_{0};
  std::atomic<uint64_t> unauthenticated_{0};
};

}  // namespace tagfleet::http

#endif  // TAGFLEET_HTTP_ACCESS_POLICY_H_
