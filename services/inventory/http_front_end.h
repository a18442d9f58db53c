#ifndef TAGFLEET_SERVICES_INVENTORY_HTTP_FRONT_END_H_
#define TAGFLEET_SERVICES_INVENTORY_HTTP_FRONT_END_H_

#include <cstdint>

#include "common/status.h"
#include "http/access_policy.h"
#include "http/server.h"
#include "services/inventory/http_api.h"
#include "services/inventory/shared_tag_store.h"

namespace tagfleet::inventory {

struct InventoryHttpOptions {
  http::ServerOptions server;
  // Tokens guard the API's paths (kApiPrefix); the OpenAPI document stays open.
  http::AccessOptions access;
  HttpApiOptions api;
};

// The inventory's HTTP server: http::Server with the access policy (rate limit, CORS, tokens)
// in front of the API's routes. Other routes (e.g. telemetry) may be mounted on routes() before
// Start.
class InventoryHttpFrontEnd {
 public:
  // `tags` and `changes` must outlive this.
  InventoryHttpFrontEnd(const SharedTagStore& tags, const SharedChangeLog& changes,
                        InventoryHttpOptions options);

  httplib::Server& routes() { return server_.routes(); }
  [[nodiscard]] Status Start() { return server_.Start(); }
  void Stop() { server_.Stop(); }
  uint16_t port() const { return server_.port(); }
  http::ListenAddress bound_address() const { return server_.bound_address(); }
  const http::AccessPolicy& policy() const { return policy_; }

 private:
  http::Server server_;
  http::AccessPolicy policy_;
  InventoryHttpApi api_;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_HTTP_FRONT_END_H_
