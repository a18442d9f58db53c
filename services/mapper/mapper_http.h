#ifndef TAGFLEET_SERVICES_MAPPER_MAPPER_HTTP_H_
#define TAGFLEET_SERVICES_MAPPER_MAPPER_HTTP_H_

#include <memory>

#include "common/status.h"
#include "services/mapper/live_map.h"
#include "services/mapper/mapper_options.h"
#include "services/mapper/trajectory_routes.h"
#include "telemetry/node_telemetry.h"

// http/server.h is included by the .cc files, after every header that includes Eigen (see
// live_map_routes.h).
namespace tagfleet::http {
class Server;
}  // namespace tagfleet::http

namespace tagfleet::mapper {

// The mapper's HTTP front end (--http-listen, docs/http.md): one server carrying every route the
// mapper serves (the live map's, docs/live-map.md; the whole trajectories, kTrajectoriesPath;
// /metrics, /healthz, /readyz, docs/metrics.md), started, with the bound port written to
// --http-port-file if given. `live_map`, `telemetry` and what `trajectories` reads must outlive
// the server.
[[nodiscard]] StatusOr<std::unique_ptr<http::Server>> StartMapperHttp(
    const MapperOptions& options, const LiveMap& live_map,
    const telemetry::NodeTelemetry& telemetry, TrajectorySource trajectories);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_MAPPER_HTTP_H_
