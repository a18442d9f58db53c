// Fingerprint database at fleet scale (docs/benchmarks.md, "Fingerprint database"): insert rate
// with group sync, bytes per stored inquiry, recovery time, and query latency of the inverted
// index against a brute-force scan, at 10k, 100k and 1M inquiries of a simulated warehouse.
//
//   build/bin/fingerprint_db_bench [--sizes=10000,100000,1000000] [--dir=/tmp]
//
// Each size builds a fresh store on disk (in --dir, default $TMPDIR or /tmp) through the public
// API with a 10 ms group commit, exactly as the mapper would fill it, then measures on it.

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/synthetic_warehouse.h"
#include "fingerprint_db/testing/temp_dir.h"
#include "slam/similarity/combined_fingerprint_builder.h"

namespace tagfleet::db {
namespace {

using slam::SimilarityMeasure;
using Clock = std::chrono::steady_clock;

constexpr int kRobots = 10;
constexpr size_t kQueries = 2000;
constexpr uint64_t kExcludeSeqs = 200;  // 100 inquiries, 10 m of the robot's own recent path.

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of this thread or of the whole process. The benchmark machine is shared, so wall time
// includes waiting for a core; CPU time shows the work itself.
double CpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

size_t RssBytes() {
  std::ifstream in("/proc/self/statm");
  size_t pages_total = 0, pages_rss = 0;
  in >> pages_total >> pages_rss;
  return pages_rss * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

uint64_t DirBytes(const std::string& dir) {
  uint64_t bytes = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file()) bytes += e.file_size();
  }
  return bytes;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

struct Key {
  std::string robot;
  uint64_t seq = 0;
};

// One filled store and what was measured while filling it.
struct BenchStore {
  size_t inquiries = 0;
  std::unique_ptr<testing::TempDir> dir;
  std::unique_ptr<FingerprintStore> store;
  std::vector<Key> query_keys;
  double insert_s = 0.0;
  double insert_cpu_s = 0.0;  // All threads (puts and the group-commit thread).
  double inserts_per_s = 0.0;
  StoreStats recovered_stats;  // After reopening from the snapshot (no growth slack).
  size_t recovered_rss = 0;    // RSS growth of that open.
  size_t combined = 0;
  StoreStats stats;
  size_t rss_growth = 0;
  uint64_t wal_bytes = 0;
  uint64_t snapshot_dir_bytes = 0;
  double recovery_wal_s = 0.0;
  double recovery_wal_cpu_s = 0.0;  // All threads.
  double snapshot_s = 0.0;
  double recovery_snapshot_s = 0.0;
  double recovery_snapshot_cpu_s = 0.0;
  double mean_tags_per_antenna = 0.0;
  double mean_combined_tags_per_antenna = 0.0;
  double mean_window = 0.0;  // Inquiries per combined fingerprint.
};

// What was measured on one filled store; a copy, because the store is freed before the next size.
struct Measured {
  double insert_s = 0.0, insert_cpu_s = 0.0, inserts_per_s = 0.0;
  size_t combined = 0;
  StoreStats stats, recovered_stats;
  size_t recovered_rss = 0;
  uint64_t wal_bytes = 0, snapshot_dir_bytes = 0;
  double recovery_wal_s = 0.0, recovery_wal_cpu_s = 0.0, snapshot_s = 0.0;
  double recovery_snapshot_s = 0.0, recovery_snapshot_cpu_s = 0.0;
  double mean_tags_per_antenna = 0.0, mean_combined_tags_per_antenna = 0.0, mean_window = 0.0;
};

struct Row {
  std::optional<Measured> s;
  std::map<SimilarityMeasure, std::pair<double, double>> index_us;      // median, p99
  std::map<SimilarityMeasure, std::pair<double, double>> index_cpu_us;  // median, p99
  std::map<SimilarityMeasure, double> brute_ms;                         // median
  std::map<SimilarityMeasure, double> candidates;                       // mean per query
  std::map<SimilarityMeasure, double> rescored;
  std::map<SimilarityMeasure, double> scored;
  std::map<SimilarityMeasure, double> postings;
  std::map<SimilarityMeasure, double> exhaustive_share;
  std::map<SimilarityMeasure, size_t> brute_queries;
  size_t mismatches = 0;
  size_t scratch_bytes = 0;  // The query's per-document accumulators, once allocated.
};

std::unique_ptr<BenchStore> g_store;
std::map<size_t, Row> g_rows;
std::string g_dir_base;

StoreOptions BenchOptions() {
  StoreOptions o;
  o.sync_interval_s = 0.010;
  return o;
}

void Fill(benchmark::State& state, size_t n) {
  for (auto _ : state) {
    g_store.reset();  // Free the previous size first.
    auto b = std::make_unique<BenchStore>();
    b->inquiries = n;
    b->dir = std::make_unique<testing::TempDir>(g_dir_base);
    const size_t rss0 = RssBytes();
    auto opened = FingerprintStore::Open(b->dir->path(), BenchOptions());
    if (!opened.ok()) {
      state.SkipWithError(opened.status().ToString().c_str());
      return;
    }
    b->store = std::move(opened).value();
    FingerprintStore& store = *b->store;

    testing::WarehouseOptions wo;
    wo.aisles = 20;
    wo.aisle_length_m = 50.0;
    testing::SyntheticWarehouse warehouse(wo, 42);
    for (uint32_t t = 0; t < warehouse.num_tags(); ++t) {
      if (!store.InternTag(testing::SyntheticWarehouse::EpcOf(t)).ok()) std::abort();
    }
    std::vector<testing::SyntheticWarehouse::Driver> drivers;
    std::vector<slam::CombinedFingerprintBuilder> builders;
    std::vector<std::deque<uint64_t>> moving(kRobots);
    std::vector<std::string> names;
    for (int r = 0; r < kRobots; ++r) {
      drivers.emplace_back(warehouse);
      builders.push_back(
          std::move(slam::CombinedFingerprintBuilder::Create(slam::CombinedFingerprintOptions{}))
              .value());
      names.push_back("agv-" + std::to_string(r));
    }
    // Generated in chunks outside the timed region: only the store's work is timed.
    struct Pending {
      int robot;
      testing::WarehouseStep step;
      std::optional<slam::CombinedFingerprint> combined;
      std::vector<uint64_t> window;
      slam::Inquiry inquiry;  // Built here, so that the timed loop holds only the store's work.
      slam::OdometrySample odometry;
    };
    std::mt19937 rng(7);
    size_t done = 0, seen_combined = 0, formed = 0;
    double tag_sum = 0.0, combined_tags = 0.0, window_sum = 0.0;
    while (done < n) {
      const size_t chunk = std::min<size_t>(50000, n - done);
      std::vector<Pending> batch;
      batch.reserve(chunk);
      for (size_t i = 0; i < chunk; ++i) {
        const int r = static_cast<int>((done + i) % kRobots);
        Pending p{r, drivers[r].Next(), std::nullopt, {}, {}, {}};
        tag_sum += static_cast<double>(p.step.fingerprint.antennas[0].size() +
                                       p.step.fingerprint.antennas[1].size());
        const slam::Inquiry inquiry{names[r], p.step.stamp_s, p.step.fingerprint};
        auto step = builders[r].Add(p.step.inquiry_seq, inquiry, p.step.odom_pose);
        if (!step.ok()) std::abort();
        if (step->moving()) {
          moving[r].push_back(p.step.inquiry_seq);
          if (moving[r].size() > 400) moving[r].pop_front();
        }
        if (step->combined) {
          combined_tags += static_cast<double>(step->combined->antennas[0].sums.size() +
                                               step->combined->antennas[1].sums.size());
          window_sum += step->combined->n;
          ++formed;
          p.window.assign(moving[r].end() - step->combined->n, moving[r].end());
          p.combined = std::move(step->combined);
        }
        p.inquiry = {names[r], p.step.stamp_s, p.step.fingerprint};
        p.odometry = {names[r], p.step.stamp_s, p.step.odom_pose};
        batch.push_back(std::move(p));
      }
      const auto t0 = Clock::now();
      const double c0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
      for (const Pending& p : batch) {
        const std::string& robot = names[p.robot];
        if (!store.PutOdometry(p.step.odometry_seq, p.odometry).ok() ||
            !store.PutInquiry(p.step.inquiry_seq, p.inquiry).ok()) {
          std::abort();
        }
        if (p.combined) {
          if (!store.PutCombined(robot, *p.combined, p.window).ok()) std::abort();
          // Reservoir sample of query keys over all stored combined fingerprints.
          ++seen_combined;
          if (b->query_keys.size() < kQueries) {
            b->query_keys.push_back({robot, p.combined->newest_seq});
          } else if (const size_t j = rng() % seen_combined; j < kQueries) {
            b->query_keys[j] = {robot, p.combined->newest_seq};
          }
        }
      }
      b->insert_s += Seconds(t0, Clock::now());
      b->insert_cpu_s += CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
      done += chunk;
    }
    const auto t0 = Clock::now();
    const double c0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    if (!store.Sync().ok()) std::abort();
    b->insert_s += Seconds(t0, Clock::now());
    b->insert_cpu_s += CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
    b->inserts_per_s = static_cast<double>(n) / b->insert_s;
    b->mean_tags_per_antenna = tag_sum / (2.0 * static_cast<double>(n));
    b->mean_combined_tags_per_antenna = combined_tags / (2.0 * static_cast<double>(formed));
    b->mean_window = window_sum / static_cast<double>(formed);
    b->stats = store.Stats();
    b->combined = b->stats.combined;
    b->rss_growth = RssBytes() - rss0;
    b->wal_bytes = DirBytes(b->dir->path());

    // Recovery from the log alone, then from a snapshot.
    if (!store.Close().ok()) std::abort();
    b->store.reset();
    double cpu0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    auto reopened = FingerprintStore::Open(b->dir->path(), BenchOptions());
    if (!reopened.ok()) std::abort();
    b->recovery_wal_cpu_s = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
    b->recovery_wal_s = (*reopened)->recovery_report().seconds;
    const auto s0 = Clock::now();
    if (!(*reopened)->Snapshot().ok()) std::abort();
    b->snapshot_s = Seconds(s0, Clock::now());
    if (!(*reopened)->Close().ok()) std::abort();
    reopened = StatusOr<std::unique_ptr<FingerprintStore>>(nullptr);  // Release.
    malloc_trim(0);
    const size_t rss1 = RssBytes();
    cpu0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    auto from_snapshot = FingerprintStore::Open(b->dir->path(), BenchOptions());
    if (!from_snapshot.ok()) std::abort();
    b->recovery_snapshot_cpu_s = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
    b->recovered_rss = RssBytes() - rss1;
    b->recovered_stats = (*from_snapshot)->Stats();
    b->recovery_snapshot_s = (*from_snapshot)->recovery_report().seconds;
    b->snapshot_dir_bytes = DirBytes(b->dir->path());
    b->store = std::move(from_snapshot).value();

    state.counters["inserts_per_s"] = b->inserts_per_s;
    state.counters["bytes_per_inquiry"] =
        static_cast<double>(b->stats.memory.total() + b->stats.query_scratch_bytes) /
        static_cast<double>(n);
    state.counters["recovery_wal_s"] = b->recovery_wal_s;
    state.counters["recovery_snapshot_s"] = b->recovery_snapshot_s;
    Measured m;
    m.insert_s = b->insert_s;
    m.insert_cpu_s = b->insert_cpu_s;
    m.inserts_per_s = b->inserts_per_s;
    m.combined = b->combined;
    m.stats = b->stats;
    m.recovered_stats = b->recovered_stats;
    m.recovered_rss = b->recovered_rss;
    m.wal_bytes = b->wal_bytes;
    m.snapshot_dir_bytes = b->snapshot_dir_bytes;
    m.recovery_wal_s = b->recovery_wal_s;
    m.recovery_wal_cpu_s = b->recovery_wal_cpu_s;
    m.snapshot_s = b->snapshot_s;
    m.recovery_snapshot_s = b->recovery_snapshot_s;
    m.recovery_snapshot_cpu_s = b->recovery_snapshot_cpu_s;
    m.mean_tags_per_antenna = b->mean_tags_per_antenna;
    m.mean_combined_tags_per_antenna = b->mean_combined_tags_per_antenna;
    m.mean_window = b->mean_window;
    g_rows[n].s = m;
    g_store = std::move(b);
  }
}

// Builds the query of a stored key: its combined fingerprint and newest raw inquiry.
struct QueryInput {
  slam::CombinedFingerprint combined;
  slam::Fingerprint inquiry;
  Key key;
};

std::vector<QueryInput> QueryInputs(FingerprintStore& store, const std::vector<Key>& keys) {
  std::vector<QueryInput> out;
  for (const Key& k : keys) {
    QueryInput q;
    q.combined = *store.GetCombined(k.robot, k.seq);
    q.inquiry = store.GetInquiry(k.robot, k.seq)->fingerprint;
    q.key = k;
    out.push_back(std::move(q));
  }
  return out;
}

QueryRequest RequestFor(const QueryInput& q, SimilarityMeasure m) {
  QueryRequest r;
  r.measure = m;
  r.combined = &q.combined;
  r.inquiry = &q.inquiry;
  r.top_k = 5;
  r.exclude_recent.push_back(
      {q.key.robot, q.key.seq > kExcludeSeqs ? q.key.seq - kExcludeSeqs : 0});
  return r;
}

void Query(benchmark::State& state, size_t n, SimilarityMeasure m) {
  for (auto _ : state) {
    if (!g_store || g_store->inquiries != n) {
      state.SkipWithError("store not built");
      return;
    }
    FingerprintStore& store = *g_store->store;
    const std::vector<QueryInput> inputs = QueryInputs(store, g_store->query_keys);
    std::vector<double> us, cpu_us;
    double candidates = 0.0, rescored = 0.0, scored = 0.0, postings = 0.0;
    size_t exhaustive = 0;
    for (const QueryInput& q : inputs) {
      const QueryRequest r = RequestFor(q, m);
      const auto t0 = Clock::now();
      const double c0 = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
      StatusOr<std::vector<QueryMatch>> result = store.Query(r);
      cpu_us.push_back((CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - c0) * 1e6);
      us.push_back(Seconds(t0, Clock::now()) * 1e6);
      if (!result.ok()) std::abort();
      benchmark::DoNotOptimize(result);
      const QueryStats qs = store.last_query_stats();
      candidates += static_cast<double>(qs.candidates);
      rescored += static_cast<double>(qs.rescored);
      scored += static_cast<double>(qs.scored);
      postings += static_cast<double>(qs.postings_visited);
      if (qs.exhaustive) ++exhaustive;
    }
    Row& row = g_rows[n];
    row.index_us[m] = {Percentile(us, 0.5), Percentile(us, 0.99)};
    row.index_cpu_us[m] = {Percentile(cpu_us, 0.5), Percentile(cpu_us, 0.99)};
    row.scratch_bytes = std::max(row.scratch_bytes, store.Stats().query_scratch_bytes);
    row.candidates[m] = candidates / static_cast<double>(inputs.size());
    row.rescored[m] = rescored / static_cast<double>(inputs.size());
    row.scored[m] = scored / static_cast<double>(inputs.size());
    row.postings[m] = postings / static_cast<double>(inputs.size());
    row.exhaustive_share[m] = static_cast<double>(exhaustive) / static_cast<double>(inputs.size());
    state.counters["median_us"] = row.index_us[m].first;
    state.counters["p99_us"] = row.index_us[m].second;
    state.counters["candidates"] = row.candidates[m];
  }
}

void BruteForce(benchmark::State& state, size_t n, SimilarityMeasure m, size_t queries) {
  for (auto _ : state) {
    if (!g_store || g_store->inquiries != n) {
      state.SkipWithError("store not built");
      return;
    }
    FingerprintStore& store = *g_store->store;
    std::vector<Key> keys(g_store->query_keys.begin(),
                          g_store->query_keys.begin() + static_cast<std::ptrdiff_t>(std::min(
                                                            queries, g_store->query_keys.size())));
    const std::vector<QueryInput> inputs = QueryInputs(store, keys);
    std::vector<double> ms;
    Row& row = g_rows[n];
    for (const QueryInput& q : inputs) {
      const QueryRequest r = RequestFor(q, m);
      const auto t0 = Clock::now();
      StatusOr<std::vector<QueryMatch>> brute = store.BruteForceQuery(r);
      ms.push_back(Seconds(t0, Clock::now()) * 1e3);
      StatusOr<std::vector<QueryMatch>> indexed = store.Query(r);
      if (!brute.ok() || !indexed.ok()) std::abort();
      if (*brute != *indexed) ++row.mismatches;
    }
    row.brute_ms[m] = Percentile(ms, 0.5);
    row.brute_queries[m] = inputs.size();
    state.counters["median_ms"] = row.brute_ms[m];
    state.counters["mismatches"] = static_cast<double>(row.mismatches);
  }
}

void PrintTable() {
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("\nload average during the run: %.1f %.1f %.1f on %ld cores\n", load[0], load[1],
              load[2], sysconf(_SC_NPROCESSORS_ONLN));
  std::printf(
      "\n| inquiries | inserts/s wall (CPU-bound) | bytes/inquiry while filling | bytes/inquiry "
      "after restart (RSS growth of the open) | disk bytes/inquiry (WAL; snapshot) | recovery s "
      "wall (CPU) from WAL; from snapshot | snapshot s | tags/antenna |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const auto& [n, row] : g_rows) {
    if (!row.s) continue;
    const Measured* s = &*row.s;
    const double per = static_cast<double>(n);
    std::printf(
        "| %zu | %.0f (%.0f) | %.0f | %.0f (%.0f) | %.0f; %.0f | %.2f (%.2f); %.2f (%.2f) | %.2f | "
        "%.1f |\n",
        n, s->inserts_per_s, per / s->insert_cpu_s,
        static_cast<double>(s->stats.memory.total() + row.scratch_bytes) / per,
        static_cast<double>(s->recovered_stats.memory.total() + row.scratch_bytes) / per,
        static_cast<double>(s->recovered_rss) / per, static_cast<double>(s->wal_bytes) / per,
        static_cast<double>(s->snapshot_dir_bytes) / per, s->recovery_wal_s, s->recovery_wal_cpu_s,
        s->recovery_snapshot_s, s->recovery_snapshot_cpu_s, s->snapshot_s,
        s->mean_tags_per_antenna);
  }
  std::printf(
      "\n| inquiries | measure | index median us wall (CPU) | index p99 us wall (CPU) | "
      "postings/query | candidates/query | scored/query | unpruned share | rescored/query | "
      "brute force median ms (queries) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [n, row] : g_rows) {
    for (SimilarityMeasure m : slam::kAllSimilarityMeasures) {
      auto it = row.index_us.find(m);
      if (it == row.index_us.end()) continue;
      const auto& cpu = row.index_cpu_us.at(m);
      auto b = row.brute_ms.find(m);
      char brute[64] = "-";
      if (b != row.brute_ms.end()) {
        std::snprintf(brute, sizeof(brute), "%.1f (%zu)", b->second, row.brute_queries.at(m));
      }
      std::printf(
          "| %zu | %s | %.0f (%.0f) | %.0f (%.0f) | %.0f | %.0f | %.0f | %.2f | %.1f | %s |\n", n,
          std::string(slam::SimilarityMeasureName(m)).c_str(), it->second.first, cpu.first,
          it->second.second, cpu.second, row.postings.at(m), row.candidates.at(m), row.scored.at(m),
          row.exhaustive_share.at(m), row.rescored.at(m), brute);
    }
  }
  for (const auto& [n, row] : g_rows) {
    if (!row.s) continue;
    std::printf(
        "%zu: %zu combined fingerprints, %.1f tags per antenna, %.1f inquiries per window\n", n,
        row.s->combined, row.s->mean_combined_tags_per_antenna, row.s->mean_window);
  }
  size_t mismatches = 0, compared = 0;
  for (const auto& [n, row] : g_rows) {
    mismatches += row.mismatches;
    for (const auto& [m, q] : row.brute_queries) compared += q;
  }
  std::printf("\nindex vs brute force: %zu mismatches in %zu compared queries\n", mismatches,
              compared);
  for (const auto& [n, row] : g_rows) {
    if (!row.s) continue;
    for (int phase = 0; phase < 2; ++phase) {
      const StoreStats& st = phase == 0 ? row.s->stats : row.s->recovered_stats;
      const TableMemory& m = st.memory;
      const double per = static_cast<double>(n);
      std::printf(
          "%zu %s: bytes/inquiry: inquiry entries %.0f, inquiry counts %.0f, inquiry postings "
          "%.0f, combined entries %.0f, combined data %.0f, combined postings %.0f, odometry "
          "%.0f, per robot %.0f, tags %.0f; query scratch %.0f\n",
          n, phase == 0 ? "while filling" : "after restart", m.inquiry_entries / per,
          m.inquiry_counts / per, m.inquiry_postings / per, m.combined_entries / per,
          m.combined_data / per, m.combined_postings / per, m.odometry / per, m.per_robot / per,
          m.tags / per, static_cast<double>(row.scratch_bytes) / per);
    }
  }
}

}  // namespace
}  // namespace tagfleet::db

int main(int argc, char** argv) {
  using namespace tagfleet::db;
  std::vector<size_t> sizes = {10000, 100000, 1000000};
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--sizes=", 0) == 0) {
      sizes.clear();
      std::string list = a.substr(8);
      size_t pos = 0;
      while (pos < list.size()) {
        size_t comma = list.find(',', pos);
        if (comma == std::string::npos) comma = list.size();
        sizes.push_back(std::stoul(list.substr(pos, comma - pos)));
        pos = comma + 1;
      }
    } else if (a.rfind("--dir=", 0) == 0) {
      g_dir_base = a.substr(6);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  for (size_t n : sizes) {
    const std::string sz = std::to_string(n);
    benchmark::RegisterBenchmark(("Fill/" + sz).c_str(), [n](benchmark::State& s) { Fill(s, n); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
    for (tagfleet::slam::SimilarityMeasure m : tagfleet::slam::kAllSimilarityMeasures) {
      const std::string name(tagfleet::slam::SimilarityMeasureName(m));
      benchmark::RegisterBenchmark(("Query/" + sz + "/" + name).c_str(),
                                   [n, m](benchmark::State& s) { Query(s, n, m); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    }
    for (tagfleet::slam::SimilarityMeasure m : tagfleet::slam::kAllSimilarityMeasures) {
      const std::string name(tagfleet::slam::SimilarityMeasureName(m));
      // Brute force scores every stored fingerprint: fewer queries as the store grows.
      const size_t queries = n <= 10000 ? 200 : n <= 100000 ? 40 : 5;
      benchmark::RegisterBenchmark(
          ("BruteForce/" + sz + "/" + name).c_str(),
          [n, m, queries](benchmark::State& s) { BruteForce(s, n, m, queries); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  PrintTable();
  return 0;
}
