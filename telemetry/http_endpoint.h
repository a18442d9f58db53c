#ifndef TAGFLEET_TELEMETRY_HTTP_ENDPOINT_H_
#define TAGFLEET_TELEMETRY_HTTP_ENDPOINT_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/status.h"
#include "http/listen_address.h"
#include "telemetry/node_telemetry.h"

// Not included: cpp-httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers in
// every translation unit that includes it first; the server stays inside http_endpoint.cc.
namespace tagfleet::http {
class Server;
}  // namespace tagfleet::http

namespace tagfleet::telemetry {

inline constexpr std::string_view kHttpListenFlag = "--http-listen";
inline constexpr std::string_view kHttpPortFileFlag = "--http-port-file";

// A node's HTTP front end as given on its command line; off unless --http-listen is given.
struct HttpEndpointFlags {
  std::string listen;     // HOST:PORT (http/listen_address.h); empty: no HTTP server.
  std::string port_file;  // Written with the bound port once listening (for port 0).
};

// Adds --http-listen (checked with http::ParseListenAddress, so a bad address is a usage error)
// and --http-port-file to `app`.
void AddHttpEndpointFlags(CLI::App& app, HttpEndpointFlags* flags);

// The address to listen on, std::nullopt without --http-listen. InvalidArgument: a bad address,
// or --http-port-file without --http-listen.
[[nodiscard]] StatusOr<std::optional<http::ListenAddress>> ParseHttpEndpoint(
    const HttpEndpointFlags& flags);

// A running http::Server with the telemetry routes; stops when destroyed.
class TelemetryServer {
 public:
  explicit TelemetryServer(std::unique_ptr<http::Server> server);
  ~TelemetryServer();
  TelemetryServer(const TelemetryServer&) = delete;
  TelemetryServer& operator=(const TelemetryServer&) = delete;

  uint16_t port() const;
  // Ends the open connections and joins the server's threads; idempotent.
  void Stop();

 private:
  std::unique_ptr<http::Server> server_;
};

// Starts an http::Server on `address` with the telemetry routes of `telemetry` (which must
// outlive it) and, if `port_file` is not empty, writes the bound port there (one line, written
// atomically, so a test that waits for the file never reads half of it).
[[nodiscard]] StatusOr<std::unique_ptr<TelemetryServer>> StartTelemetryServer(
    const http::ListenAddress& address, const std::string& port_file,
    const NodeTelemetry& telemetry);

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_HTTP_ENDPOINT_H_
