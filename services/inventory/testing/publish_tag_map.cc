// tagfleet-publish-tag-map: publishes a tag map CSV (epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,
// last_seen[,robot], the mapper's DATA/tags_estimated.csv) on tagfleet/tag_map and keeps the
// writer alive, so that transient-local history reaches inventory replicas that start later.
// A stand-in for the mapper in the inventory's multi-process tests.
#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <string>

#include "common/cli.h"
#include "io/tag_map_csv.h"
#include "io/text_file.h"
#include "services/inventory/tag_map_entries.h"
#include "transport/participant.h"
#include "transport/publisher.h"

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-publish-tag-map: publishes the entries of a tag map CSV on tagfleet/tag_map "
      "(reliable, transient-local) and keeps them available to late subscribers until SIGTERM, "
      "SIGINT or --duration-s. Prints 'published N' on stdout once written.\n"
      "Exit status: 0 done, 1 file or DDS failure, 2 bad usage."};
  std::string csv;
  std::string partition;
  io::TagMapCsvOptions csv_options;
  uint64_t map_version = 1;
  int domain = -1;
  double duration_s = 0.0;
  app.add_option("--csv", csv, "Tag map CSV")->required();
  app.add_option("--partition", partition, "DDS partition (default: none)");
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--robot", csv_options.default_robot,
                 "last_robot of every entry when the CSV has no robot column")
      ->capture_default_str();
  app.add_option("--map-version", map_version, "map_version of every entry")->capture_default_str();
  app.add_option("--duration-s", duration_s, "Exit after this long (0: wait for a signal)")
      ->check(CLI::Range(0.0, 1.0e6));
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;

  StatusOr<std::string> text = io::ReadTextFile(csv);
  if (!text.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-map: %s\n", text.status().message().c_str());
    return 1;
  }
  auto rows = io::ParseTagMapCsv(*text, csv, csv_options);
  if (!rows.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-map: %s\n", rows.status().message().c_str());
    return 1;
  }
  const std::vector<transport::TagMapEntryMsg> entries =
      inventory::ToTagMapEntries(*rows, map_version);

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto participant = transport::Participant::Create(transport::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-map: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  transport::PublisherOptions options;
  options.partition = partition;
  auto publisher = transport::Publisher<transport::TagMapEntryMsg>::Create(*participant, options);
  if (!publisher.ok()) {
    std::fprintf(stderr, "tagfleet-publish-tag-map: %s\n", publisher.status().ToString().c_str());
    return 1;
  }
  for (const transport::TagMapEntryMsg& e : entries) {
    if (const Status s = publisher->Write(e); !s.ok()) {
      std::fprintf(stderr, "tagfleet-publish-tag-map: %s: %s\n", e.epc.ToString().c_str(),
                   s.ToString().c_str());
      return 1;
    }
  }
  std::printf("published %zu\n", entries.size());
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
