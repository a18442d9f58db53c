// tagfleet-mapper: the central mapping service (docs/mapper.md).
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "services/mapper/mapper_options.h"
#include "services/mapper/mapper_service.h"

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-mapper: stores the fleet's RFID inquiries and odometry durably, acknowledges "
      "them, detects loop closures, optimises every robot's pose graph and publishes corrected "
      "trajectories. SIGTERM or SIGINT: stop, final optimisation, write DATA/estimated.csv."};
  mapper::MapperOptions options;
  mapper::MapperCli cli;
  mapper::AddMapperOptions(app, &options, &cli);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  if (const Status s = mapper::FinishMapperOptions(cli, &options); !s.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: %s\n", s.message().c_str());
    return 2;
  }

  // Every thread started from here on inherits the mask; the signals are taken by sigwait below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  StatusOr<std::unique_ptr<mapper::MapperService>> service = mapper::MapperService::Create(options);
  if (!service.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: %s\n", service.status().ToString().c_str());
    const StatusCode c = service.status().code();
    return c == StatusCode::kInvalidArgument || c == StatusCode::kFailedPrecondition ? 2 : 1;
  }
  (*service)->Start();
  spdlog::info("mapper: running (incarnation {:016x})", (*service)->incarnation());
  int received = 0;
  sigwait(&signals, &received);
  spdlog::info("mapper: {} received, stopping", received == SIGTERM ? "SIGTERM" : "SIGINT");
  const Status stopped = (*service)->Stop(/*final_outputs=*/true);
  if (!stopped.ok()) {
    std::fprintf(stderr, "tagfleet-mapper: stopping: %s\n", stopped.ToString().c_str());
    return 1;
  }
  spdlog::info("mapper: stopped");
  return 0;
}
