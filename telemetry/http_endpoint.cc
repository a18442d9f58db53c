#include "telemetry/http_endpoint.h"

#include <spdlog/spdlog.h>

#include "http/server.h"
#include "io/text_file.h"
#include "telemetry/telemetry_routes.h"

namespace tagfleet::telemetry {

void AddHttpEndpointFlags(CLI::App& app, HttpEndpointFlags* flags) {
  app.add_option(std::string(kHttpListenFlag), flags->listen,
                 "Serve /metrics, /healthz and /readyz over HTTP on HOST:PORT (127.0.0.1:9100, "
                 "[::1]:9100; port 0: any free port, see --http-port-file). Default: no HTTP")
      ->check([](const std::string& text) -> std::string {
        const StatusOr<http::ListenAddress> address = http::ParseListenAddress(text);
        return address.ok() ? std::string() : address.status().message();
      });
  app.add_option(std::string(kHttpPortFileFlag), flags->port_file,
                 "Once listening, write the bound HTTP port to this file");
}

StatusOr<std::optional<http::ListenAddress>> ParseHttpEndpoint(const HttpEndpointFlags& flags) {
  if (flags.listen.empty()) {
    if (!flags.port_file.empty())
      return InvalidArgumentError(std::string(kHttpPortFileFlag) + " needs " +
                                  std::string(kHttpListenFlag));
    return std::optional<http::ListenAddress>();
  }
  StatusOr<http::ListenAddress> address = http::ParseListenAddress(flags.listen);
  if (!address.ok()) return address.status().WithContext(std::string(kHttpListenFlag));
  return std::optional<http::ListenAddress>(std::move(address).value());
}

TelemetryServer::TelemetryServer(std::unique_ptr<http::Server> server)
    : server_(std::move(server)) {}

TelemetryServer::~TelemetryServer() { Stop(); }

uint16_t TelemetryServer::port() const { return server_->port(); }

void TelemetryServer::Stop() { server_->Stop(); }

StatusOr<std::unique_ptr<TelemetryServer>> StartTelemetryServer(const http::ListenAddress& address,
                                                                const std::string& port_file,
                                                                const NodeTelemetry& telemetry) {
  http::ServerOptions options;
  options.listen = address;
  auto server = std::make_unique<http::Server>(options);
  MountTelemetryRoutes(server->routes(), telemetry);
  TAGFLEET_RETURN_IF_ERROR(server->Start());
  if (!port_file.empty()) {
    const Status written =
        io::WriteTextFileAtomically(port_file, std::to_string(server->port()) + "\n");
    if (!written.ok()) {
      server->Stop();
      return written.WithContext(std::string(kHttpPortFileFlag));
    }
  }
  return std::make_unique<TelemetryServer>(std::move(server));
}

}  // namespace tagfleet::telemetry
