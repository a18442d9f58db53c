#include "http/access_policy.h"

#include <cmath>
#include <string>

#include "http/server.h"

namespace tagfleet::http {

AccessPolicy::AccessPolicy(AccessOptions options) : options_(std::move(options)) {
  if (options_.rate_limit) limiter_ = std::make_unique<RateLimiter>(*options_.rate_limit);
}

void AccessPolicy::Install(httplib::Server& routes) {
  routes.set_pre_routing_handler(
      [this](const httplib::Request& req, httplib::Response& res) { return Check(req, res); });
}

httplib::Server::HandlerResponse AccessPolicy::Check(const httplib::Request& req,
                                                     httplib::Response& res) {
  using R = httplib::Server::HandlerResponse;
  DisableCompression(req);
  if (limiter_) {
    double retry_after_s = 1.0;
    if (!limiter_->Allow(req.remote_addr, RateLimiter::Clock::now(), &retry_after_s)) {
      rate_limited_.fetch_add(1, std::memory_order_relaxed);
      res.set_header("Retry-After", std::to_string(static_cast<int64_t>(std::ceil(retry_after_s))));
      // A connection is served by one worker thread for as long as it is kept alive: asking the
      // flooding client to close hands the worker to the next connection in the queue.
      res.set_header("Connection", "close");
      ReplyError(res, 429, "rate_limited",
                 "too many requests from " + req.remote_addr + "; retry later");
      return R::Handled;
    }
  }
  if (!options_.cors_origin.empty()) {
    res.set_header("Access-Control-Allow-Origin", options_.cors_origin);
    res.set_header("Vary", "Origin");
    if (req.method == "OPTIONS") {
      res.set_header("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type");
      res.set_header("Access-Control-Max-Age", "600");
      res.status = 204;
      return R::Handled;
    }
  }
  if (options_.tokens &&
      req.path.compare(0, options_.protected_prefix.size(), options_.protected_prefix) == 0) {
    const std::optional<std::string> caller =
        options_.tokens->Authenticate(req.get_header_value("Authorization"));
    if (!caller) {
      unauthenticated_.fetch_add(1, std::memory_order_relaxed);
      res.set_header("WWW-Authenticate", "Bearer");
      ReplyError(res, 401, "unauthenticated",
                 req.has_header("Authorization") ? "the bearer token is not known"
                                                 : "give a bearer token (Authorization: Bearer "
                                                   "TOKEN)");
      return R::Handled;
    }
  }
  return R::Unhandled;
}

}  // namespace tagfleet::http
