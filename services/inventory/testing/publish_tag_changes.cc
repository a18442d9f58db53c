// tagfleet-publish-tag-changes: publishes synthetic tag changes on tagfleet/tag_change and keeps
// the writer alive, so that its transient-local history reaches inventory replicas that start
// later. A stand-in for the mapper's change detection in the inventory's multi-process tests.
//
// Change seq s (s = --first-seq, ...): EPC E280116060000200000 followed by s as 5 hex digits,
// kind moved, appeared, missing in turn (seq 1 moved), detected at 1000 + 10 s seconds, changed
// 5 s before; old position (s, 1), new (s, 3) in metres, as the kind carries them; map version 1.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "common/cli.h"
#include "transport/participant.h"
#include "transport/publisher.h"

namespace {

tagfleet::transport::TagChangeMsg SyntheticChange(uint64_t seq) {
  using namespace tagfleet;
  transport::TagChangeMsg c;
  c.seq = seq;
  c.epc = *slam::Epc::Parse(fmt::format("E280116060000200000{:05X}", seq & 0xFFFFF));
  c.kind = slam::kTagChangeKinds[(seq - 1) % slam::kTagChangeKinds.size()];
  c.detected_s = 1000.0 + 10.0 * static_cast<double>(seq);
  c.change_s = c.detected_s - 5.0;
  if (slam::HasOldPosition(c.kind)) {
    c.old_x_m = static_cast<double>(seq);
    c.old_y_m = 1.0;
  }
  if (slam::HasNewPosition(c.kind)) {
    c.new_x_m = static_cast<double>(seq);
    c.new_y_m = 3.0;
  }
  c.map_version = 1;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-publish-tag-changes: publishes --count synthetic tag changes on "
      "tagfleet/tag_change (reliable, transient-local) and keeps them available to late "
      "subscribers until SIGTERM, SIGINT or --duration-s. Prints 'published N' on stdout once "
      "written.\nExit status: 0 done, 1 DDS failure, 2 bad usage."};
  std::string partition;
  int domain = -1;
  uint64_t count = 10;
  uint64_t first_seq = 1;
  int period_ms = 0;
  double duration_s = 0.0;
  app.add_option("--count", count, "Changes to publish")->capture_default_str();
  app.add_option("--first-seq", first_seq, "seq of the first change (>= 1)")
      ->capture_default_str()
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40));
  app.add_option("--period-ms", period_ms, "Pause between two changes, ms")
      ->capture_default_str()
      ->check(CLI::Range(0, 60000));
  app.add_option("--partition", partition, "DDS partition (default: none)");
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--duration-s", duration_s, "Exit after this long (0: wait for a signal)")
      ->check(CLI::Range(0.0, 1.0e6));
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto participant = transport::Participant::Create(transport::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-changes: %s\n",
                 participant.status().ToString().c_str());
    return 1;
  }
  transport::PublisherOptions options;
  options.partition = partition;
  auto publisher = transport::Publisher<transport::TagChangeMsg>::Create(*participant, options);
  if (!publisher.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-changes: %s\n",
                 publisher.status().ToString().c_str());
    return 1;
  }
  for (uint64_t i = 0; i < count; ++i) {
    if (i > 0 && period_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    const transport::TagChangeMsg c = SyntheticChange(first_seq + i);
    if (const Status s = publisher->Write(c); !s.ok()) {
      std::fprintf(stderr, "tagfleet-publish-tag-changes: change %llu: %s\n",
                   static_cast<unsigned long long>(c.seq), s.ToString().c_str());
      return 1;
    }
  }
  std::printf("published %llu\n", static_cast<unsigned long long>(count));
  std::fflush(stdout);

  if (duration_s > 0.0) {
    timespec timeout{};
    timeout.tv_sec = static_cast<time_t>(duration_s);
    timeout.tv_nsec = static_cast<long>((duration_s - static_cast<double>(timeout.tv_sec)) * 1e9);
    while (sigtimedwait(&signals, nullptr, &timeout) < 0 && errno == EINTR) {
    }
  } else {
    int received = 0;
    sigwait(&signals, &received);
  }
  return 0;
}
