// tagfleet-agent: one robot's agent. Publishes the robot's odometry and inquiries from a source
// (simulator, dataset replay, or the robot's own software streaming lines) to the mapper over
// DDS, keeps everything the mapper has not made durable (spooled on the robot for live sources)
// and resends it when needed, and logs the corrections the mapper's optimisation implies.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "agents/robot/agent_loop.h"
#include "agents/robot/live_flags.h"
#include "agents/robot/source_spec.h"
#include "common/cli.h"
#include "telemetry/http_endpoint.h"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) { g_stop.store(true); }

// The agent's own exit code (common/cli.h: programs add theirs from 3 up): SIGINT or SIGTERM came
// before everything was acknowledged.
constexpr int kExitStoppedIncomplete = 3;

}  // namespace

int main(int argc, char** argv) {
  using tagfleet::agent::AgentExit;
  CLI::App app{
      "tagfleet-agent: publishes one robot's RFID inquiries and odometry to the mapper over DDS, "
      "resends whatever the mapper has not acknowledged, and logs the corrections it gets back.\n"
      "Exit status: 0 everything acknowledged (for unix: and tcp:, which never end: stopped by a "
      "signal with nothing unacknowledged), 1 failure or timeout (a missing or malformed "
      "dataset or a damaged spool included), 2 bad usage, 3 stopped by a signal before "
      "everything was acknowledged."};
  tagfleet::agent::AgentOptions options;
  std::string source_text;
  double timeout_s = 0.0, linger_s = 0.0, resend_after_s = 2.0, status_period_s = 1.0;
  spdlog::level::level_enum log_level = spdlog::level::info;
  app.add_option("--robot", options.robot, "Robot id, e.g. r1 (1-64 of A-Z a-z 0-9 _ . -)")
      ->required();
  app.add_option("--source", source_text,
                 "sim:SCENARIO[:SEED] (simulate in-process; robots are r1, r2, ...), "
                 "replay:DATASET_DIR (this robot's rows of a dataset folder), or a live stream "
                 "of JSON lines (docs/live-robots.md): stdin:, unix:PATH or tcp:HOST:PORT")
      ->required();
  app.add_option("--rate", options.rate,
                 "Stream seconds per wall second: 1 real time, 20 twenty times faster, 0 as fast "
                 "as flow control allows")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e6));
  app.add_option("--timeout-s", timeout_s,
                 "Exit 1 if not everything is acknowledged this many seconds after the start "
                 "(0: wait forever)")
      ->check(CLI::Range(0.0, 1.0e7));
  app.add_option("--linger-s", linger_s,
                 "After everything is acknowledged keep running this long, logging corrections")
      ->check(CLI::Range(0.0, 1.0e7));
  app.add_option("--outbox-capacity", options.outbox.capacity,
                 "Messages held above the ack watermark; the source pauses when full")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--window", options.outbox.max_in_flight,
                 "Messages sent but not yet acknowledged (keep below the mapper's reader depth)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--resend-after-s", resend_after_s,
                 "Resend from the watermark when it has not moved this long")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 3600.0));
  app.add_option("--status-period-s", status_period_s, "Heartbeat period on tagfleet/status")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 3600.0));
  app.add_option("--partition", options.partition, "DDS partition (default: none)");
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  tagfleet::telemetry::HttpEndpointFlags http_flags;
  tagfleet::telemetry::AddHttpEndpointFlags(app, &http_flags);
  tagfleet::agent::LiveFlags live_flags;
  tagfleet::agent::AddLiveFlags(app, &live_flags);
  tagfleet::cli::AddLogLevelOption(app, &log_level);
  tagfleet::cli::AddConfigFileOption(app);
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(log_level);
  spdlog::set_pattern("[%H:%M:%S.%e] [agent " + options.robot + "] [%^%l%$] %v");

  const auto http_address = tagfleet::telemetry::ParseHttpEndpoint(http_flags);
  if (!http_address.ok()) {
    std::fprintf(stderr, "tagfleet-agent: %s\n", http_address.status().message().c_str());
    return tagfleet::cli::kExitUsage;
  }
  const auto spec = tagfleet::agent::ParseSourceSpec(source_text);
  if (!spec.ok()) {
    std::fprintf(stderr, "tagfleet-agent: %s\n", spec.status().message().c_str());
    return tagfleet::cli::kExitUsage;
  }
  auto live_options = tagfleet::agent::LiveOptionsFromFlags(live_flags, *spec);
  auto spool = tagfleet::agent::SpoolFromFlags(live_flags, *spec, options.robot);
  for (const tagfleet::Status& s : {live_options.status(), spool.status()}) {
    if (s.ok()) continue;
    std::fprintf(stderr, "tagfleet-agent: %s\n", s.message().c_str());
    return s.code() == tagfleet::StatusCode::kInvalidArgument ? tagfleet::cli::kExitUsage
                                                              : tagfleet::cli::kExitFailure;
  }
  options.spool = *spool;
  auto seconds = [](double s) {
    return std::chrono::milliseconds(static_cast<int64_t>(s * 1000.0 + 0.5));
  };
  options.timeout = seconds(timeout_s);
  options.linger = seconds(linger_s);
  options.outbox.stall_timeout = seconds(resend_after_s);
  options.status_period = seconds(status_period_s);
  options.domain = tagfleet::transport::Domain::FromFlag(domain);

  auto source = tagfleet::agent::OpenSource(*spec, options.robot, *live_options);
  if (!source.ok()) {
    std::fprintf(stderr, "tagfleet-agent: %s\n", source.status().message().c_str());
    // The simulator reads no file: its only refusal is a --robot it does not simulate. A replay
    // fails on its dataset (missing, malformed, or without this robot): a runtime failure.
    return spec->kind == tagfleet::agent::SourceSpec::Kind::kSim ? tagfleet::cli::kExitUsage
                                                                 : tagfleet::cli::kExitFailure;
  }
  if (const tagfleet::Status s = tagfleet::agent::WritePortFile(live_flags, **source); !s.ok()) {
    std::fprintf(stderr, "tagfleet-agent: %s\n", s.ToString().c_str());
    return tagfleet::cli::kExitFailure;
  }
  auto loop = tagfleet::agent::AgentLoop::Create(options, std::move(*source));
  if (!loop.ok()) {
    std::fprintf(stderr, "tagfleet-agent: %s\n", loop.status().ToString().c_str());
    // kInvalidArgument: the options (checked before any DDS entity exists); else DDS failed.
    return loop.status().code() == tagfleet::StatusCode::kInvalidArgument
               ? tagfleet::cli::kExitUsage
               : tagfleet::cli::kExitFailure;
  }
  std::unique_ptr<tagfleet::telemetry::TelemetryServer> http_server;
  if (http_address->has_value()) {
    auto started = tagfleet::telemetry::StartTelemetryServer(**http_address, http_flags.port_file,
                                                             (*loop)->telemetry());
    if (!started.ok()) {
      std::fprintf(stderr, "tagfleet-agent: %s\n", started.status().ToString().c_str());
      return tagfleet::cli::kExitFailure;
    }
    http_server = std::move(started).value();
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const tagfleet::agent::AgentReport report = (*loop)->Run(g_stop);
  if (http_server) http_server->Stop();
  switch (report.exit) {
    case AgentExit::kAllAcknowledged:
      spdlog::info("{}", report.message);
      return tagfleet::cli::kExitOk;
    case AgentExit::kStopped:
      spdlog::warn("{}", report.message);
      return report.complete ? tagfleet::cli::kExitOk : kExitStoppedIncomplete;
    case AgentExit::kTimedOut:
    case AgentExit::kFailed:
      spdlog::error("{}", report.message);
      return tagfleet::cli::kExitFailure;
  }
  return tagfleet::cli::kExitFailure;
}
