// tagfleet-mapper: the central mapping service (docs/mapper.md).
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>

#include "common/cli.h"
#include "services/mapper/mapper_options.h"
#include "services/mapper/mapper_service.h"

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-mapper: stores the fleet's RFID inquiries and odometry durably, acknowledges "
      "them, detects loop closures, optimises every robot's pose graph and publishes corrected "
      "trajectories. SIGTERM or SIGINT: stop, final optimisation, write DATA/estimated.csv.\n"
      "Exit status: 0 stopped cleanly, 1 runtime failure (a missing or malformed calibration or "
      "data directory included), 2 bad usage (also options that contradict DATA's recorded ones "
      "without --force)."};
  mapper::MapperOptions options;
  mapper::MapperCli mapper_cli;
  mapper::AddMapperOptions(app, &options, &mapper_cli);
  spdlog::level::level_enum log_level = spdlog::level::info;
  cli::AddLogLevelOption(app, &log_level);
  cli::AddConfigFileOption(app);
  if (const auto exit_code = cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(log_level);
  if (const Status s = mapper::FinishMapperOptions(mapper_cli, &options); !s.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: %s\n", s.message().c_str());
    return cli::kExitUsage;
  }

  // Every thread started from here on inherits the mask; the signals are taken by sigwait below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  StatusOr<std::unique_ptr<mapper::MapperService>> service =
      // With --http-listen the service serves /healthz (STARTING) before it recovers the store.
      mapper::MapperService::Create(options);
  if (!service.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: %s\n", service.status().ToString().c_str());
    // kFailedPrecondition: the command line does not fit the data directory (a refused restart,
    // no --calibration at the first start, --site-plan without a start pose). Everything else,
    // a missing or malformed file included (kInvalidArgument from a parser), is a runtime failure.
    return service.status().code() == StatusCode::kFailedPrecondition ? cli::kExitUsage
                                                                      : cli::kExitFailure;
  }
  (*service)->Start();
  spdlog::info("mapper: running (incarnation {:016x})", (*service)->incarnation());
  int received = 0;
  sigwait(&signals, &received);
  spdlog::info("mapper: {} received, stopping", received == SIGTERM ? "SIGTERM" : "SIGINT");
  const Status stopped = (*service)->Stop(/*final_outputs=*/true);
  if (!stopped.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: stopping: %s\n", stopped.ToString().c_str());
    return cli::kExitFailure;
  }
  spdlog::info("mapper: stopped");
  return cli::kExitOk;
}
