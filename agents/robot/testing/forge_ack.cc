// tagfleet-forge-ack: a test tool that plays the attacker of docs/security.md: it publishes an
// acknowledgement that no mapper sent, Ack{--robot, --incarnation, --watermark}, which an agent
// without DDS Security takes for a restarted mapper's and drops its outbox up to the watermark.
// It keeps the writer (and with it the transient-local ack) alive for --duration-s.
//
//   tagfleet-forge-ack --robot r1 --incarnation 5eedf00d --watermark 1000000000 [--domain D]
//
// Exit status: 0 written to at least one matched reader, 1 DDS failure, 2 bad usage,
// 3 refused by DDS Security (the writer or the topic is not granted), 4 no reader matched
// within --wait-readers-s (e.g. every reader refused this participant).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "common/cli.h"
#include "transport/participant.h"
#include "transport/publisher.h"

int main(int argc, char** argv) {
  namespace tt = tagfleet::transport;
  CLI::App app{"Publishes a forged acknowledgement (a test of what DDS Security refuses)."};
  std::string partition, incarnation_hex = "5eedf00d";
  tt::AckMsg ack;
  ack.robot = "r1";
  ack.inquiry_watermark = 1000000000;
  int domain = -1;
  double wait_readers_s = 10.0, duration_s = 3.0;
  app.add_option("--robot", ack.robot, "Robot whose ack to forge")->capture_default_str();
  app.add_option("--incarnation", incarnation_hex, "Mapper incarnation, hexadecimal")
      ->capture_default_str();
  app.add_option("--watermark", ack.inquiry_watermark, "Inquiry and odometry watermark")
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default)");
  app.add_option("--partition", partition, "DDS partition");
  app.add_option("--wait-readers-s", wait_readers_s, "Wait this long for an ack reader")
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "Keep the forged ack available this long")
      ->capture_default_str();
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_pattern("[%H:%M:%S.%e] [forge-ack] [%^%l%$] %v");
  try {
    ack.incarnation = std::stoull(incarnation_hex, nullptr, 16);
  } catch (const std::exception&) {
    std::fprintf(stderr, "forge-ack: --incarnation '%s' is not hexadecimal\n",
                 incarnation_hex.c_str());
    return tagfleet::cli::kExitUsage;
  }
  ack.odometry_watermark = ack.inquiry_watermark;

  auto participant = tt::Participant::Create(tt::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "forge-ack: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  tt::PublisherOptions options;
  options.partition = partition;
  auto publisher = tt::Publisher<tt::AckMsg>::Create(*participant, options);
  if (!publisher.ok()) {
    std::fprintf(stderr, "forge-ack: %s\n", publisher.status().ToString().c_str());
    const bool refused =
        publisher.status().message().find("Not Allowed By Security") != std::string::npos;
    return refused ? 3 : 1;
  }
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(wait_readers_s * 1000));
  if (!publisher->WaitForSubscribers(1, wait).ok()) {
    std::fprintf(stderr, "forge-ack: no ack reader matched within %.1f s\n", wait_readers_s);
    return 4;
  }
  if (const tagfleet::Status s = publisher->Write(ack); !s.ok()) {
    std::fprintf(stderr, "forge-ack: %s\n", s.ToString().c_str());
    return 1;
  }
  auto matched = publisher->MatchedSubscribers();
  std::printf("forged ack %s incarnation %llx watermark %llu written to %u reader(s)\n",
              ack.robot.c_str(), static_cast<unsigned long long>(ack.incarnation),
              static_cast<unsigned long long>(ack.inquiry_watermark), matched.ok() ? *matched : 0);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(duration_s * 1000)));
  return 0;
}
