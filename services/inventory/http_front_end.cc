#include "services/inventory/http_front_end.h"

#include <utility>

namespace tagfleet::inventory {
namespace {

http::AccessOptions GuardingTheApi(http::AccessOptions access) {
  access.protected_prefix = kApiPrefix;
  return access;
}

}  // namespace

InventoryHttpFrontEnd::InventoryHttpFrontEnd(const SharedTagStore& tags,
                                             const SharedChangeLog& changes,
                                             InventoryHttpOptions options)
    : server_(std::move(options.server)),
      policy_(GuardingTheApi(std::move(options.access))),
      api_(tags, changes, options.api) {
  policy_.Install(server_.routes());
  api_.Mount(server_.routes());
}

}  // namespace tagfleet::inventory
