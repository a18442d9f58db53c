// inventory_http_server: serves the inventory's HTTP API (services/inventory/http_api.h) from a
// synthetic tag map, without DDS, for bench/inventory_http_load.sh. A writer thread stands in for
// the DDS loop: it re-estimates a chunk of tags every period under the store's write lock and
// reports how long it waited for the lock and how long a chunk took, so that a run with and one
// without HTTP load show what the readers cost the loop.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "http/listen_address.h"
#include "io/text_file.h"
#include "services/inventory/http_front_end.h"
#include "services/inventory/shared_tag_store.h"

namespace {

using namespace tagfleet;
using Clock = std::chrono::steady_clock;

// A warehouse of shelves 2 m apart with a tag every 0.1 m along them.
transport::TagMapEntryMsg SyntheticTag(uint64_t i, uint64_t map_version) {
  transport::TagMapEntryMsg e;
  e.epc = *slam::Epc::Parse(fmt::format("E2801160{:016X}", i));
  e.x_m = 0.1 * static_cast<double>(i % 1000);
  e.y_m = 2.0 * static_cast<double>(i / 1000);
  e.cov_xx_m2 = 0.01 + 0.0001 * static_cast<double>(i % 97);
  e.cov_xy_m2 = 0.001;
  e.cov_yy_m2 = 0.02;
  e.n_reads = 1 + static_cast<uint32_t>(i % 20);
  e.last_seen_s = 1000.0 + static_cast<double>(i % 5000);
  e.last_robot = fmt::format("r{}", 1 + i % 3);
  e.map_version = map_version;
  return e;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "inventory_http_server: the inventory HTTP API over a synthetic tag map, no DDS "
      "(bench/inventory_http_load.sh). SIGTERM or SIGINT stops it and prints the writer's "
      "lock waits and chunk times.\nExit status: 0 stopped, 1 cannot listen, 2 bad usage."};
  size_t tags = 100000;
  std::string listen_text = "127.0.0.1:0";
  std::string port_file, epc_file;
  int threads = http::ServerOptions{}.worker_threads;  // tagfleet-inventory's default too
  size_t chunk = 256;
  double period_s = 0.01;
  spdlog::level::level_enum log_level = spdlog::level::warn;
  app.add_option("--tags", tags, "Tags in the synthetic map")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--http-listen", listen_text, "HOST:PORT (port 0: any free port)")
      ->capture_default_str();
  app.add_option("--http-port-file", port_file, "Write the bound port here once listening");
  app.add_option("--http-threads", threads, "HTTP worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--epc-file", epc_file, "Write every EPC of the map here, one per line");
  app.add_option("--writer-chunk", chunk, "Tags the writer re-estimates per period (0: no writer)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--writer-period-s", period_s, "Writer period, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0001, 10.0));
  cli::AddLogLevelOption(app, &log_level);
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  spdlog::set_level(log_level);
  StatusOr<http::ListenAddress> listen = http::ParseListenAddress(listen_text);
  if (!listen.ok()) {
    std::fprintf(stderr, "inventory_http_server: --http-listen: %s\n",
                 listen.status().message().c_str());
    return cli::kExitUsage;
  }

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  inventory::SharedTagStore store;
  store.Write([&](inventory::TagStore& s) {
    for (uint64_t i = 0; i < tags; ++i) (void)s.Upsert(SyntheticTag(i, 1));
  });
  store.SetReady();
  if (!epc_file.empty()) {
    std::string text;
    for (uint64_t i = 0; i < tags; ++i) text += SyntheticTag(i, 1).epc.ToString() + "\n";
    if (const Status s = io::WriteTextFileAtomically(epc_file, text); !s.ok()) {
      std::fprintf(stderr, "inventory_http_server: %s\n", s.ToString().c_str());
      return cli::kExitFailure;
    }
  }

  inventory::InventoryHttpOptions options;
  options.server.listen = *listen;
  options.server.worker_threads = threads;
  const inventory::SharedChangeLog changes;
  inventory::InventoryHttpFrontEnd front_end(store, changes, options);
  if (const Status s = front_end.Start(); !s.ok()) {
    std::fprintf(stderr, "inventory_http_server: %s\n", s.ToString().c_str());
    return cli::kExitFailure;
  }
  if (!port_file.empty()) {
    if (const Status s =
            io::WriteTextFileAtomically(port_file, std::to_string(front_end.port()) + "\n");
        !s.ok()) {
      std::fprintf(stderr, "inventory_http_server: %s\n", s.ToString().c_str());
      return cli::kExitFailure;
    }
  }
  std::printf("serving %zu tags on %s\n", tags, front_end.bound_address().ToString().c_str());
  std::fflush(stdout);

  std::atomic<bool> stop{false};
  std::vector<double> waits_us, chunks_us;
  std::thread writer([&] {
    if (chunk == 0) return;
    uint64_t next = 0, version = 2;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
    Clock::time_point due = Clock::now();
    while (!stop.load()) {
      std::vector<transport::TagMapEntryMsg> batch;
      batch.reserve(chunk);
      for (size_t k = 0; k < chunk; ++k) {
        transport::TagMapEntryMsg e = SyntheticTag(next, version);
        e.x_m += 0.01 * static_cast<double>(version % 7);
        batch.push_back(std::move(e));
        if (++next == tags) {
          next = 0;
          ++version;
        }
      }
      const Clock::time_point t0 = Clock::now();
      Clock::time_point locked;
      store.Write([&](inventory::TagStore& s) {
        locked = Clock::now();
        for (const auto& e : batch) (void)s.Upsert(e);
      });
      const Clock::time_point t1 = Clock::now();
      waits_us.push_back(std::chrono::duration<double, std::micro>(locked - t0).count());
      chunks_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      due += period;
      std::this_thread::sleep_until(due);
    }
  });

  int received = 0;
  sigwait(&signals, &received);
  stop.store(true);
  writer.join();
  front_end.Stop();
  if (chunk > 0) {
    std::printf(
        "writer: %zu chunks of %zu upserts; lock wait p50 %.1f us, p99 %.1f us, max %.1f us; "
        "chunk p50 %.1f us, p99 %.1f us, max %.1f us\n",
        chunks_us.size(), chunk, Percentile(waits_us, 0.5), Percentile(waits_us, 0.99),
        Percentile(waits_us, 1.0), Percentile(chunks_us, 0.5), Percentile(chunks_us, 0.99),
        Percentile(chunks_us, 1.0));
  }
  return cli::kExitOk;
}
