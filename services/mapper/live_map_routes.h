#ifndef TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ROUTES_H_
#define TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ROUTES_H_

#include "services/mapper/live_map.h"

// Not included here: <httplib.h> brings <resolv.h>, whose `_res` macro breaks Eigen's headers
// when they come after it.
namespace httplib {
class Server;
}  // namespace httplib

namespace tagfleet::mapper {

// URL paths of the live map (docs/live-map.md); the page (web/live_map.js) uses the same.
inline constexpr char kLiveStatePath[] = "/v1/live/state";
inline constexpr char kLiveTagsPath[] = "/v1/live/tags";
inline constexpr char kLiveLayoutPath[] = "/v1/live/layout";

// Mounts the page (GET / and its script) and the JSON endpoints over `live_map`, which must
// outlive the server.
void MountLiveMapRoutes(httplib::Server& server, const LiveMap& live_map);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ROUTES_H_
