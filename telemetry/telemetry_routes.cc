#include "telemetry/telemetry_routes.h"

#include <httplib.h>

#include <chrono>
#include <string>

#include "http/server.h"
#include "telemetry/prometheus_text.h"
#include "transport/status_counters.h"

namespace tagfleet::telemetry {
namespace {

double NowUnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

nlohmann::json HealthJson(const transport::StatusMsg& status, double now_unix_s) {
  nlohmann::json j = {{"node", status.node},
                      {"kind", transport::NodeKindName(status.kind)},
                      {"state", transport::NodeStateName(status.state)},
                      {"detail", status.detail},
                      {"stamp_s", status.stamp_s}};
  // Before the first heartbeat there is no stamp to age.
  j["age_s"] = status.stamp_s > 0.0 ? nlohmann::json(now_unix_s - status.stamp_s) : nullptr;
  return j;
}

void MountTelemetryRoutes(httplib::Server& routes, const NodeTelemetry& telemetry) {
  routes.Get(std::string(kMetricsPath),
             [&telemetry](const httplib::Request&, httplib::Response& res) {
               res.status = 200;
               res.set_content(telemetry.RenderMetrics(), std::string(kExpositionContentType));
             });
  routes.Get(std::string(kHealthPath),
             [&telemetry](const httplib::Request&, httplib::Response& res) {
               http::ReplyJson(res, 200, HealthJson(*telemetry.Latest(), NowUnixSeconds()));
             });
  routes.Get(std::string(kReadyPath),
             [&telemetry](const httplib::Request&, httplib::Response& res) {
               const std::shared_ptr<const transport::StatusMsg> status = telemetry.Latest();
               const bool ready = status->state == transport::NodeState::kRunning;
               http::ReplyJson(res, ready ? 200 : 503, HealthJson(*status, NowUnixSeconds()));
             });
}

}  // namespace tagfleet::telemetry
