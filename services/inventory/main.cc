// tagfleet-inventory: answers where / near / box queries about the tag map (docs/inventory.md).
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "common/cli.h"
#include "services/inventory/inventory_service.h"

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-inventory: keeps the tag map published on tagfleet/tag_map and answers where / "
      "near / box queries on tagfleet/inventory/request (ask with `tagfleet query`). Any number "
      "of replicas may run; a replica that starts late receives the whole map. SIGTERM or SIGINT "
      "stops it.\nExit status: 0 stopped by a signal, 1 DDS failure, 2 bad usage."};
  inventory::InventoryServiceOptions options;
  options.name = "inventory-" + std::to_string(getpid());
  std::string query_partition;
  int domain = -1;
  double status_period_s = 1.0;
  double map_settle_s = 0.5;
  double map_max_wait_s = 10.0;
  spdlog::level::level_enum log_level = spdlog::level::info;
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
  app.add_option("--map-settle-s", map_settle_s,
                 "A starting replica answers only once the tag map stream was quiet this long "
                 "(0: at once), s")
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
  cli::AddLogLevelOption(app, &log_level);
  cli::AddConfigFileOption(app);
  if (const auto exit_code = cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(log_level);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  if (!query_partition.empty()) options.query_partition = query_partition;
  options.domain = transport::Domain::FromFlag(domain);
  const auto ms = [](double s) {
    return std::chrono::milliseconds(static_cast<int64_t>(s * 1000.0 + 0.5));
  };
  options.status_period = ms(status_period_s);
  options.map_settle = ms(map_settle_s);
  options.map_max_wait = ms(map_max_wait_s);
  if (const Status valid = options.Validate(); !valid.ok()) {
    std::fprintf(stderr, "tagfleet-inventory: %s\n", valid.message().c_str());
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
  int received = 0;
  sigwait(&signals, &received);
  (*service)->Stop();
  const inventory::InventoryStats s = (*service)->stats();
  spdlog::info(
      "inventory {}: stopped ({}); {} tags, {} requests: {} ok, {} not found, {} invalid, {} "
      "unavailable, {} busy, {} shed, {} reply failures",
      options.name, received == SIGTERM ? "SIGTERM" : "SIGINT", s.tags, s.requests, s.answered_ok,
      s.not_found, s.invalid, s.unavailable, s.busy, s.shed, s.reply_failures);
  return cli::kExitOk;
}
