#ifndef TAGFLEET_TELEMETRY_TELEMETRY_ROUTES_H_
#define TAGFLEET_TELEMETRY_TELEMETRY_ROUTES_H_

#include <nlohmann/json.hpp>
#include <string_view>

#include "telemetry/node_telemetry.h"
#include "transport/messages.h"

// Declared, not included: see telemetry/http_endpoint.h (cpp-httplib before Eigen breaks Eigen).
namespace httplib {
class Server;
}  // namespace httplib

namespace tagfleet::telemetry {

inline constexpr std::string_view kMetricsPath = "/metrics";
inline constexpr std::string_view kHealthPath = "/healthz";
inline constexpr std::string_view kReadyPath = "/readyz";

// The body of /healthz and /readyz: {"node", "kind", "state" (as on the wire: STARTING, RUNNING,
// DEGRADED, STOPPING), "detail", "stamp_s" (the heartbeat's wall-clock time), "age_s" (now minus
// stamp_s)}.
nlohmann::json HealthJson(const transport::StatusMsg& status, double now_unix_s);

// Mounts on `routes`:
//   GET /metrics  the Prometheus text of the node (RenderNodeMetrics)
//   GET /healthz  200 while the process serves, whatever its state
//   GET /readyz   200 only while RUNNING, else 503
// `telemetry` must outlive the server. The handlers read only its latest snapshot.
void MountTelemetryRoutes(httplib::Server& routes, const NodeTelemetry& telemetry);

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_TELEMETRY_ROUTES_H_
