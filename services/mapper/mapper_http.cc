#include "services/mapper/mapper_http.h"

#include <string>

#include "http/listen_address.h"
#include "http/server.h"
#include "io/text_file.h"
#include "services/mapper/live_map_routes.h"
#include "telemetry/telemetry_routes.h"

namespace tagfleet::mapper {

StatusOr<std::unique_ptr<http::Server>> StartMapperHttp(const MapperOptions& options,
                                                        const LiveMap& live_map,
                                                        const telemetry::NodeTelemetry& telemetry,
                                                        TrajectorySource trajectories) {
  StatusOr<http::ListenAddress> listen = http::ParseListenAddress(options.http_listen);
  if (!listen.ok()) return listen.status().WithContext("--http-listen");
  http::ServerOptions server_options;
  server_options.listen = *listen;
  auto server = std::make_unique<http::Server>(server_options);
  MountLiveMapRoutes(server->routes(), live_map);
  MountTrajectoryRoutes(server->routes(), std::move(trajectories));
  telemetry::MountTelemetryRoutes(server->routes(), telemetry);
  TAGFLEET_RETURN_IF_ERROR(server->Start());
  if (!options.http_port_file.empty()) {
    const Status written =
        io::WriteTextFileAtomically(options.http_port_file, std::to_string(server->port()) + "\n");
    if (!written.ok()) return written.WithContext("--http-port-file");
  }
  return server;
}

}  // namespace tagfleet::mapper
