#ifndef TAGFLEET_SERVICES_INVENTORY_HTTP_API_H_
#define TAGFLEET_SERVICES_INVENTORY_HTTP_API_H_

#include <cstddef>
#include <functional>

#include "http/server.h"
#include "services/inventory/query_engine.h"
#include "services/inventory/shared_change_log.h"
#include "services/inventory/shared_tag_store.h"

// The inventory's HTTP/JSON API (docs/http-api.md, services/inventory/openapi.json): the
// handlers, answering from a replica's in-memory map. Nothing here touches DDS.
namespace tagfleet::inventory {

struct HttpApiOptions {
  QueryLimits limits;
  // EPCs of one POST /v1/tags:lookup at most.
  size_t max_lookup_epcs = 1000;
  // Told of every answered tag query (a lookup counts as one where query) with its status and
  // time, on the HTTP worker thread, e.g. InventoryService::RecordQuery for /metrics.
  std::function<void(transport::QueryKind, transport::ReplyStatus, double seconds)> on_query;
};

// The paths, defined once (the OpenAPI document names the same).
inline constexpr char kOpenApiPath[] = "/openapi.json";
inline constexpr char kApiPrefix[] = "/v1/";

class InventoryHttpApi {
 public:
  // `tags` and `changes` must outlive the routes this mounts.
  InventoryHttpApi(const SharedTagStore& tags, const SharedChangeLog& changes,
                   HttpApiOptions options);

  // GET /v1/tags/{epc}, GET /v1/tags?near=|box=, POST /v1/tags:lookup, GET /v1/changes and
  // GET /openapi.json. This object must outlive the server's use of the routes.
  void Mount(httplib::Server& routes) const;

  const HttpApiOptions& options() const { return options_; }

 private:
  // Runs `handle` and reports the query to options_.on_query by the reply's HTTP status.
  void Counted(transport::QueryKind kind, const httplib::Response& res,
               const std::function<void()>& handle) const;
  void GetTag(const httplib::Request& req, httplib::Response& res) const;
  void ListTags(const httplib::Request& req, httplib::Response& res) const;
  void Lookup(const httplib::Request& req, httplib::Response& res) const;
  void ListChanges(const httplib::Request& req, httplib::Response& res) const;

  const SharedTagStore& tags_;
  const SharedChangeLog& changes_;
  HttpApiOptions options_;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_HTTP_API_H_
