// tagfleet-inventory: answers where / near / box queries about the tag map (docs/inventory.md).
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "common/cli.h"
#include "http/listen_address.h"
#include "io/text_file.h"
#include "services/inventory/http_front_end.h"
#include "services/inventory/inventory_service.h"
#include "telemetry/telemetry_routes.h"

namespace {

std::chrono::milliseconds Ms(double s) {
  return std::chrono::milliseconds(static_cast<int64_t>(s * 1000.0 + 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-inventory: keeps the tag map published on tagfleet/tag_map and answers where / "
      "near / box queries on tagfleet/inventory/request (ask with `tagfleet query`). Any number "
      "of replicas may run; a replica that starts late receives the whole map. SIGTERM or SIGINT "
      "stops it. With --http-listen it also serves the HTTP/JSON API (docs/http-api.md).\nExit "
      "status: 0 stopped by a signal, 1 DDS or HTTP failure or an unreadable token file, 2 bad "
      "usage."};
  inventory::InventoryServiceOptions options;
  options.name = "inventory-" + std::to_string(getpid());
  std::string query_partition;
  int domain = -1;
  double status_period_s = 1.0;
  double map_settle_s = 0.5;
  double map_max_wait_s = 10.0;
  spdlog::level::level_enum log_level = spdlog::level::info;
  std::string http_listen, http_port_file, http_token_file, http_cors_origin;
  double http_rate_rps = 100.0, http_rate_burst = 200.0;
  size_t http_rate_clients = 4096;
  double http_read_timeout_s = 5.0, http_write_timeout_s = 5.0, http_keep_alive_s = 5.0;
  // http::Server's default: on one core, 8 workers served a third of what 4 did
  // (docs/benchmarks.md, "Inventory HTTP API").
  int http_threads = http::ServerOptions{}.worker_threads;
  size_t http_max_lookup = inventory::HttpApiOptions{}.max_lookup_epcs;
  app.add_option("--name", options.name,
                 "Node id in heartbeats on tagfleet/status (default: inventory-<pid>)");
  app.add_option("--partition", options.partition,
                 "DDS partition of the tag map and the heartbeat: the mapper's (default: none)");
  app.add_option("--query-partition", query_partition,
                 "DDS partition of requests and replies (default: --partition). Replicas that "
                 "share one all answer every request; give each its own to split clients.");
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--cell-size-m", options.cell_size_m, "Grid cell of the spatial index, m")
      ->capture_default_str()
      ->check(CLI::Range(inventory::SpatialIndex::kMinCellSizeM,
                         inventory::SpatialIndex::kMaxCellSizeM));
  app.add_option("--per-client-queue", options.per_client_queue,
                 "Requests of one client waiting at most; more are answered 'busy, retry'")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--max-clients", options.max_clients,
                 "Clients with waiting requests at most; more are answered 'busy, retry'")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-open-requests", options.max_open_requests,
                 "Requests one participant may hold open (written, never unregistered); its "
                 "requests beyond are dropped unanswered")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--busy-replies-per-round", options.busy_replies_per_round,
                 "'Busy' replies sent per round of the loop; more refused requests are dropped")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-radius-m", options.limits.max_radius_m, "Largest near radius, m")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1.0e6));
  app.add_option("--max-box-area-m2", options.limits.max_box_area_m2, "Largest box area, m²")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1.0e13));
  app.add_option("--max-changes", options.max_changes,
                 "Tag changes kept (the newest by seq); each about 120 bytes of memory")
      ->capture_default_str()
      ->check(CLI::Range(size_t{1}, size_t{100000000}));
  app.add_option("--map-settle-s", map_settle_s,
                 "A starting replica answers only once the tag map stream (for changes "
                 "queries: the tag change stream) was quiet this long (0: at once), s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--map-max-wait-s", map_max_wait_s,
                 "...or this long after the first tag map sample, if it never pauses, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--status-period-s", status_period_s,
                 "Heartbeat period on tagfleet/status, s (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--http-listen", http_listen,
                 "Serve the HTTP/JSON API (docs/http-api.md) on HOST:PORT (port 0: any free "
                 "port; default: no HTTP)");
  app.add_option("--http-port-file", http_port_file,
                 "Write the bound HTTP port to this file once listening (for port 0)");
  app.add_option("--http-token-file", http_token_file,
                 "Require a bearer token on /v1: one 'NAME TOKEN' per line (default: open API)");
  app.add_option("--http-cors-origin", http_cors_origin,
                 "Let browser scripts of this origin call the API (default: no CORS)");
  app.add_option("--http-rate-limit-rps", http_rate_rps,
                 "Requests per second per client address (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e7));
  app.add_option("--http-rate-limit-burst", http_rate_burst,
                 "Requests one address may send at once after a pause")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1.0e7));
  app.add_option("--http-rate-limit-clients", http_rate_clients,
                 "Client addresses tracked by the rate limit at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--http-read-timeout-s", http_read_timeout_s,
                 "Disconnect a client that sends nothing for this long, s")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--http-write-timeout-s", http_write_timeout_s,
                 "Disconnect a client that reads nothing for this long, s")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--http-keep-alive-s", http_keep_alive_s,
                 "Close a kept-alive connection idle for this long, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--http-threads", http_threads,
                 "HTTP worker threads: connections served at once (each holds one while open)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--http-max-lookup", http_max_lookup, "EPCs per POST /v1/tags:lookup at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cli::AddLogLevelOption(app, &log_level);
  cli::AddConfigFileOption(app);
  if (const auto exit_code = cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(log_level);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  if (!query_partition.empty()) options.query_partition = query_partition;
  options.domain = transport::Domain::FromFlag(domain);
  options.status_period = Ms(status_period_s);
  options.map_settle = Ms(map_settle_s);
  options.map_max_wait = Ms(map_max_wait_s);
  if (const Status valid = options.Validate(); !valid.ok()) {
    std::fprintf(stderr, "tagfleet-inventory: %s\n", valid.message().c_str());
    return cli::kExitUsage;
  }
  std::optional<inventory::InventoryHttpOptions> http_options;
  if (!http_listen.empty()) {
    StatusOr<http::ListenAddress> listen = http::ParseListenAddress(http_listen);
    if (!listen.ok()) {
      std::fprintf(stderr, "tagfleet-inventory: --http-listen: %s\n",
                   listen.status().message().c_str());
      return cli::kExitUsage;
    }
    http_options.emplace();
    http_options->server.listen = *listen;
    http_options->server.read_timeout = Ms(http_read_timeout_s);
    http_options->server.write_timeout = Ms(http_write_timeout_s);
    http_options->server.keep_alive_timeout =
        std::chrono::seconds(static_cast<int64_t>(std::ceil(http_keep_alive_s)));
    http_options->server.worker_threads = http_threads;
    http_options->api.limits = options.limits;
    http_options->api.max_lookup_epcs = http_max_lookup;
    http_options->access.cors_origin = http_cors_origin;
    if (http_rate_rps > 0.0) {
      http_options->access.rate_limit = http::RateLimitOptions{
          .rate_per_s = http_rate_rps, .burst = http_rate_burst, .max_keys = http_rate_clients};
    }
    if (!http_token_file.empty()) {
      StatusOr<http::BearerTokens> tokens = http::BearerTokens::ReadFile(http_token_file);
      if (!tokens.ok()) {
        std::fprintf(stderr, "tagfleet-inventory: --http-token-file: %s\n",
                     tokens.status().message().c_str());
        return cli::kExitFailure;
      }
      http_options->access.tokens = std::move(*tokens);
    } else if (!http::IsLoopback(*listen)) {
      spdlog::warn(
          "inventory {}: the HTTP API on {} is open to anyone who can reach it; give "
          "--http-token-file to require tokens",
          options.name, listen->ToString());
    }
  } else if (!http_port_file.empty() || !http_token_file.empty() || !http_cors_origin.empty()) {
    std::fprintf(stderr,
                 "tagfleet-inventory: --http-port-file, --http-token-file and "
                 "--http-cors-origin need --http-listen\n");
    return cli::kExitUsage;
  }

  // Every thread started from here on inherits the mask; the signals are taken by sigwait below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  StatusOr<std::unique_ptr<inventory::InventoryService>> service =
      inventory::InventoryService::Create(options);
  if (!service.ok()) {
    std::fprintf(stderr, "tagfleet-inventory: %s\n", service.status().ToString().c_str());
    return service.status().code() == StatusCode::kInvalidArgument ? cli::kExitUsage
                                                                   : cli::kExitFailure;
  }
  (*service)->Start();
  std::unique_ptr<inventory::InventoryHttpFrontEnd> http_front_end;
  if (http_options) {
    // HTTP queries count in /metrics and the heartbeat like the DDS path's.
    http_options->api.on_query = [svc = service->get()](
                                     transport::QueryKind kind, transport::ReplyStatus status,
                                     double seconds) { svc->RecordQuery(kind, status, seconds); };
    http_front_end = std::make_unique<inventory::InventoryHttpFrontEnd>(
        (*service)->tags(), (*service)->changes(), std::move(*http_options));
    // /metrics, /healthz and /readyz beside the API, on the same port (docs/metrics.md).
    telemetry::MountTelemetryRoutes(http_front_end->routes(), (*service)->telemetry());
    if (const Status started = http_front_end->Start(); !started.ok()) {
      std::fprintf(stderr, "tagfleet-inventory: %s\n", started.ToString().c_str());
      (*service)->Stop();
      return cli::kExitFailure;
    }
    if (!http_port_file.empty()) {
      if (const Status written = io::WriteTextFileAtomically(
              http_port_file, std::to_string(http_front_end->port()) + "\n");
          !written.ok()) {
        std::fprintf(stderr, "tagfleet-inventory: --http-port-file: %s\n",
                     written.ToString().c_str());
        http_front_end->Stop();
        (*service)->Stop();
        return cli::kExitFailure;
      }
    }
  }
  int received = 0;
  sigwait(&signals, &received);
  if (http_front_end) http_front_end->Stop();
  (*service)->Stop();
  const inventory::InventoryStats s = (*service)->stats();
  spdlog::info(
      "inventory {}: stopped ({}); {} tags, {} requests: {} ok, {} not found, {} invalid, {} "
      "unavailable, {} busy, {} shed, {} reply failures",
      options.name, received == SIGTERM ? "SIGTERM" : "SIGINT", s.tags, s.requests, s.answered_ok,
      s.not_found, s.invalid, s.unavailable, s.busy, s.shed, s.reply_failures);
  return cli::kExitOk;
}
