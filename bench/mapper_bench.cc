// Mapper benchmark (docs/benchmarks.md, "Mapper"); not a test.
//  1. Ingest: a long synthetic fleet (testing::StreamingFleet: a warehouse of aisles that robots
//     explore for --explore-seconds and then revisit, moving tags, drifting odometry), generated
//     on the fly, fed to the mapper library in-process (store + sequencer + pipeline with
//     loop-closure detection on every inquiry) as fast as possible on the calling thread (plus
//     the store's sync thread): first without background optimisation (the baseline; skipped
//     with --no-baseline), then with the OptimizerLoop running. Each run is a forked child
//     process, so that its peak RSS is the mapper's own. The run with the optimiser also measures
//     the data directory's size and the time to reopen it.
//  2. Sustained: testing::SyntheticFleet (five robots per rectangular loop) published over
//     loopback DDS in real time (every robot at its inquiry rate) to a MapperService in this
//     process; checks that every message is acknowledged (no loss) and measures publish ->
//     corrected-pose latency: from writing an inquiry to receiving a trajectory sample of that
//     robot whose latest pose covers its stamp. With --sustained-on-ingest-data the service opens
//     the data directory of the ingest run with the optimiser instead, and the StreamingFleet
//     goes on where that run stopped.
//
// mapper_bench [--robots 100] [--hz 10] [--ingest-seconds 30] [--sustained-seconds 20]
//              [--explore-seconds 3600] [--moving-tag-share 0.02] [--aisles 80] [--seed 1]
//              [--no-baseline] [--sustained-on-ingest-data] [--json]
// --help lists every flag. With --json one JSON object (docs/benchmarks.md, "Long runs (JSON)")
// goes to stdout at the end and everything else to stderr.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/cli.h"
#include "services/mapper/mapper_core.h"
#include "services/mapper/mapper_service.h"
#include "services/mapper/optimizer_loop.h"
#include "services/mapper/testing/feed.h"
#include "services/mapper/testing/fleet_client.h"
#include "services/mapper/testing/streaming_fleet.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"
#include "transport/wire_limits.h"

namespace tagfleet::mapper {
namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  int robots = 100;
  double hz = 10.0;
  double ingest_s = 30.0;
  double sustained_s = 20.0;
  double explore_s = 3600.0;
  double moving_tag_share = 0.02;
  int aisles = 80;
  int initial_aisles = 6;
  double aisle_length_m = 30.0;
  uint64_t seed = 1;
  bool no_baseline = false;
  bool sustained_on_ingest_data = false;
  bool json = false;
  std::string graph = "full";                                  // method::GraphKindName
  size_t trajectory_nodes = MapperOptions{}.trajectory_nodes;  // Sustained phase's window.
};

method::GraphKind GraphOf(const Args& a) { return *method::ParseGraphKind(a.graph); }

double CpuSeconds(clockid_t clock = CLOCK_PROCESS_CPUTIME_ID) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double RssMib() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double MaxRssMib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // KiB on Linux.
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

double Ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

uint64_t DirectoryBytes(const std::filesystem::path& dir) {
  uint64_t bytes = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  }
  return bytes;
}

testing::StreamingFleetOptions FleetOptions(const Args& a, double duration_s) {
  testing::StreamingFleetOptions o;
  o.robots = a.robots;
  o.inquiry_hz = a.hz;
  o.duration_s = duration_s;
  o.aisles = a.aisles;
  o.initial_aisles = a.initial_aisles;
  o.aisle_length_m = a.aisle_length_m;
  o.explore_seconds = a.explore_s;
  o.moving_tag_share_per_h = a.moving_tag_share;
  o.seed = a.seed;
  return o;
}

MapperOptions OptionsFor(const Args& a, const std::filesystem::path& dir,
                         const testing::StreamingFleet& fleet) {
  MapperOptions options;
  options.config.method.graph = GraphOf(a);
  options.data_dir = (dir / "data").string();
  options.calibration_path = testing::WriteSyntheticCalibration(dir);
  for (size_t i = 0; i < fleet.robot_names().size(); ++i)
    options.config.start_poses.push_back({fleet.robot_names()[i], fleet.start_poses()[i]});
  return options;
}

// What a forked ingest run sends back (plain data over a pipe).
struct IngestResult {
  bool ok = false;
  uint64_t inquiries = 0, closures = 0, rounds = 0, nodes = 0, index_documents = 0;
  uint64_t tags = 0, moved_tags = 0, disk_bytes = 0, store_errors = 0, pipeline_errors = 0;
  int open_aisles = 0, visited_aisles = 0;
  double wall_s = 0, process_cpu_s = 0, generator_cpu_s = 0, mapper_cpu_s = 0;
  double per_cpu_second = 0, per_cpu_second_first_tenth = 0, per_cpu_second_last_tenth = 0;
  double detection_median_ms = 0, detection_p99_ms = 0, detection_p99_ms_last_tenth = 0;
  uint64_t detection_queries = 0;
  double max_rss_mib = 0, rss_mib_at_half = 0, max_rss_mib_with_restart = 0;
  double restart_s = -1;  // < 0: not measured.
  uint64_t restart_inquiries = 0;
};
static_assert(std::is_trivially_copyable_v<IngestResult>);

IngestResult RunIngest(const Args& a, const std::filesystem::path& dir, bool optimize, bool restart,
                       FILE* human) {
  const char* name = optimize ? "ingest + optimiser" : "ingest (baseline)";
  IngestResult r;
  testing::StreamingFleet fleet(FleetOptions(a, a.ingest_s));
  const MapperOptions options = OptionsFor(a, dir, fleet);
  auto setup = PrepareDataDir(options);
  if (!setup.ok()) {
    std::fprintf(stderr, "%s\n", setup.status().ToString().c_str());
    return r;
  }
  CoreOptions core_options;
  core_options.sync_interval_s = 0.010;
  auto core = MapperCore::Open(*setup, core_options);
  if (!core.ok()) {
    std::fprintf(stderr, "%s\n", core.status().ToString().c_str());
    return r;
  }
  auto loop = std::make_unique<OptimizerLoop>(**core, OptimizerLoopOptions{}, nullptr);
  if (optimize) loop->Start();

  const uint64_t total = fleet.total_inquiries();
  const uint64_t tenth = std::max<uint64_t>(1, total / 10);
  // The generator's CPU time (this thread's, around each batch) is not the mapper's.
  double generator_cpu = 0;
  auto mapper_cpu = [&](double cpu0) { return CpuSeconds() - cpu0 - generator_cpu; };
  double cpu_first_tenth = 0, cpu_last_tenth_start = 0, wall_last_progress = 0;
  double cpu_last_progress = 0;
  std::vector<RobotMessage> batch;
  batch.reserve(4096);
  const double cpu0 = CpuSeconds();
  const auto t0 = Clock::now();
  uint64_t inquiries = 0;
  while (true) {
    batch.clear();
    const double g0 = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    while (batch.size() < batch.capacity()) {
      std::optional<RobotMessage> m = fleet.Next();
      if (!m) break;
      batch.push_back(std::move(*m));
    }
    generator_cpu += CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - g0;
    if (batch.empty()) break;
    for (const RobotMessage& m : batch) {
      const bool inquiry = m.is_inquiry();
      testing::OfferAndApply(**core, m, fleet.tags());
      if (!inquiry) continue;
      ++inquiries;
      if (inquiries == tenth) cpu_first_tenth = mapper_cpu(cpu0);
      if (inquiries == total - tenth) cpu_last_tenth_start = mapper_cpu(cpu0);
      if (inquiries == total / 2) r.rss_mib_at_half = RssMib();
      if (inquiries % tenth == 0 || inquiries == total) {
        const double cpu = mapper_cpu(cpu0);
        const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
        const CoreStats s = (*core)->Stats();
        std::fprintf(human,
                     "%s: %3.0f %% %llu/%llu inquiries, %.0f per CPU-second and %.0f/s wall "
                     "over the last step; %.0f s wall; %zu nodes, %zu loop closures, RSS %.0f "
                     "MiB, %d aisles open, %llu tags moved\n",
                     name, 100.0 * inquiries / total, static_cast<unsigned long long>(inquiries),
                     static_cast<unsigned long long>(total),
                     Ratio(static_cast<double>(tenth), cpu - cpu_last_progress),
                     Ratio(static_cast<double>(tenth), wall - wall_last_progress), wall, s.nodes,
                     s.loop_closures, RssMib(), fleet.open_aisles(),
                     static_cast<unsigned long long>(fleet.tag_moves()));
        std::fflush(human);
        cpu_last_progress = cpu;
        wall_last_progress = wall;
      }
    }
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.process_cpu_s = CpuSeconds() - cpu0;
  r.generator_cpu_s = generator_cpu;
  r.mapper_cpu_s = r.process_cpu_s - generator_cpu;
  loop->Stop();
  r.rounds = loop->stats().rounds;
  loop.reset();

  const CoreStats s = (*core)->Stats();
  r.inquiries = s.inquiries_applied;
  r.closures = s.loop_closures;
  r.nodes = s.nodes;
  r.index_documents = s.index_documents;
  r.store_errors = s.store_errors;
  r.pipeline_errors = s.pipeline_errors;
  r.tags = fleet.tags().size();
  r.moved_tags = fleet.tag_moves();
  r.open_aisles = fleet.open_aisles();
  r.visited_aisles = fleet.visited_aisles();
  r.per_cpu_second = Ratio(static_cast<double>(inquiries), r.mapper_cpu_s);
  r.per_cpu_second_first_tenth = Ratio(static_cast<double>(tenth), cpu_first_tenth);
  r.per_cpu_second_last_tenth =
      Ratio(static_cast<double>(tenth), r.mapper_cpu_s - cpu_last_tenth_start);
  {
    std::vector<double> det = (*core)->PipelineStats().detection_seconds;
    for (double& d : det) d *= 1e3;
    r.detection_queries = det.size();
    r.detection_median_ms = Percentile(det, 0.5);
    r.detection_p99_ms = Percentile(det, 0.99);
    const size_t last = det.size() / 10;
    r.detection_p99_ms_last_tenth =
        Percentile(std::vector<double>(det.end() - std::max<size_t>(last, 1), det.end()), 0.99);
  }
  r.max_rss_mib = MaxRssMib();
  if (const Status synced = (*core)->Sync(); !synced.ok())
    std::fprintf(stderr, "sync: %s\n", synced.ToString().c_str());
  r.disk_bytes = DirectoryBytes(options.data_dir);
  if (const Status closed = (*core)->Close(); !closed.ok())
    std::fprintf(stderr, "close: %s\n", closed.ToString().c_str());
  core->reset();
  if (restart) {
    const auto r0 = Clock::now();
    auto again = PrepareDataDir(options);
    if (again.ok()) {
      auto reopened = MapperCore::Open(*again, core_options);
      r.restart_s = std::chrono::duration<double>(Clock::now() - r0).count();
      if (reopened.ok()) {
        r.restart_inquiries = (*reopened)->recovery().inquiries;
        (void)(*reopened)->Close();
      } else {
        std::fprintf(stderr, "reopen: %s\n", reopened.status().ToString().c_str());
        r.restart_s = -1;
      }
    } else {
      std::fprintf(stderr, "restart: %s\n", again.status().ToString().c_str());
    }
    r.max_rss_mib_with_restart = MaxRssMib();
  }
  r.ok = r.inquiries == total && r.store_errors == 0;
  std::fprintf(human,
               "%s: %llu inquiries in %.2f s wall, %.2f s CPU of which %.2f s the generator: "
               "%.0f per mapper CPU-second (first tenth %.0f, last tenth %.0f); detection "
               "median %.3f ms, p99 %.3f ms (last tenth %.3f ms); %llu loop closures; %llu "
               "rounds; %llu nodes, %llu index documents; peak RSS %.0f MiB (%.0f at half); "
               "%.0f bytes on disk per inquiry; restart %s\n",
               name, static_cast<unsigned long long>(r.inquiries), r.wall_s, r.process_cpu_s,
               r.generator_cpu_s, r.per_cpu_second, r.per_cpu_second_first_tenth,
               r.per_cpu_second_last_tenth, r.detection_median_ms, r.detection_p99_ms,
               r.detection_p99_ms_last_tenth, static_cast<unsigned long long>(r.closures),
               static_cast<unsigned long long>(r.rounds), static_cast<unsigned long long>(r.nodes),
               static_cast<unsigned long long>(r.index_documents), r.max_rss_mib, r.rss_mib_at_half,
               Ratio(static_cast<double>(r.disk_bytes), r.inquiries),
               r.restart_s < 0 ? "not measured" : fmt::format("{:.2f} s", r.restart_s).c_str());
  std::fflush(human);
  return r;
}

// Runs RunIngest in a child process (its peak RSS is then the run's own).
IngestResult RunIngestForked(const Args& a, const std::filesystem::path& dir, bool optimize,
                             bool restart, FILE* human) {
  std::fflush(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    close(fds[0]);
    const IngestResult r = RunIngest(a, dir, optimize, restart, human);
    const char* p = reinterpret_cast<const char*>(&r);
    size_t left = sizeof(r);
    while (left > 0) {
      const ssize_t n = write(fds[1], p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<size_t>(n);
    }
    std::fflush(nullptr);
    _exit(0);
  }
  close(fds[1]);
  IngestResult r;
  char* p = reinterpret_cast<char*>(&r);
  size_t got = 0;
  while (got < sizeof(r)) {
    const ssize_t n = read(fds[0], p + got, sizeof(r) - got);
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof(r) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "ingest child failed (status %d)\n", status);
    return {};
  }
  return r;
}

struct SustainedResult {
  size_t published = 0, inquiries_sent = 0;
  bool all_acked = false;
  size_t inquiries_mapped = 0;
  std::vector<double> latencies_ms;
  std::vector<double> max_latency_per_s_ms;  // Worst latency of the inquiries sent in second k.
  double cpu_s = 0, wall_s = 0;
  uint64_t rounds = 0;
  double last_round_s = 0;
};

// The messages to publish, in publish order, and what the robots' last seqs will be.
struct SustainedSource {
  std::function<std::optional<RobotMessage>()> next;
  double stamp_offset_s = 0;  // Message stamp - offset: when to publish it.
  const slam::TagDictionary* tags = nullptr;
  std::map<std::string, uint64_t> last_seq;
};

SustainedResult RunSustained(SustainedSource source, MapperOptions options) {
  options.dds_domain = 1 + getpid() % 200;
  options.partition = "mapper-bench-" + std::to_string(getpid());
  options.snapshot_interval_s = 0;
  options.log_period_s = 1e9;
  auto service = MapperService::Create(options);
  if (!service.ok()) {
    std::fprintf(stderr, "%s\n", service.status().ToString().c_str());
    std::exit(1);
  }
  (*service)->Start();
  auto client = testing::FleetClient::Create(options.dds_domain, options.partition, source.tags);
  if (!client.ok() || !(*client)->WaitForMapper(std::chrono::seconds(10)).ok()) std::exit(1);
  auto& c = **client;
  c.keep_log = true;
  const uint64_t mapped_before = (*service)->Stats().core.inquiries_applied;

  // Per robot: (stamp, publish time) of each inquiry.
  std::map<std::string, std::vector<std::pair<double, Clock::time_point>>> sent;
  SustainedResult r;
  const double cpu0 = CpuSeconds();
  const auto t0 = Clock::now();
  std::optional<RobotMessage> next = source.next();
  while (next) {
    const double now_s = std::chrono::duration<double>(Clock::now() - t0).count();
    while (next && next->stamp_s() - source.stamp_offset_s <= now_s) {
      const RobotMessage& m = *next;
      if (!c.Publish(m).ok()) std::fprintf(stderr, "publish failed\n");
      if (m.is_inquiry()) {
        sent[m.robot()].emplace_back(m.stamp_s(), Clock::now());
        ++r.inquiries_sent;
      }
      ++r.published;
      next = source.next();
    }
    c.Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  bool acked = true;
  for (const auto& [robot, seq] : source.last_seq)
    acked = acked && c.WaitForAck(robot, seq, (*service)->incarnation(), std::chrono::seconds(30));
  r.all_acked = acked;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  c.Poll();
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = CpuSeconds() - cpu0;
  // First trajectory sample per robot covering each inquiry's stamp.
  std::map<std::string, size_t> cursor;
  for (const auto& [at, msg] : c.trajectory_log()) {
    auto it = sent.find(msg.robot);
    if (it == sent.end()) continue;
    size_t& k = cursor[msg.robot];
    while (k < it->second.size() && it->second[k].first <= msg.latest_stamp_s) {
      const double ms =
          std::chrono::duration<double, std::milli>(at - it->second[k].second).count();
      r.latencies_ms.push_back(ms);
      const size_t second = static_cast<size_t>(
          std::max(0.0, std::chrono::duration<double>(it->second[k].second - t0).count()));
      if (r.max_latency_per_s_ms.size() <= second) r.max_latency_per_s_ms.resize(second + 1, 0.0);
      r.max_latency_per_s_ms[second] = std::max(r.max_latency_per_s_ms[second], ms);
      ++k;
    }
  }
  const MapperServiceStats s = (*service)->Stats();
  r.inquiries_mapped = s.core.inquiries_applied - mapped_before;
  r.rounds = s.optimizer.rounds;
  r.last_round_s = s.optimizer.last_round_s;
  (void)(*service)->Stop(false);
  return r;
}

// A JSON object written by hand: snake_case keys, finite numbers.
class JsonObject {
 public:
  JsonObject& Num(const std::string& key, double v) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", std::isfinite(v) ? v : 0.0);
    return Raw(key, buf);
  }
  JsonObject& Int(const std::string& key, uint64_t v) { return Raw(key, std::to_string(v)); }
  JsonObject& Bool(const std::string& key, bool v) { return Raw(key, v ? "true" : "false"); }
  JsonObject& Str(const std::string& key, const std::string& v) {
    return Raw(key, "\"" + v + "\"");
  }
  JsonObject& Obj(const std::string& key, const JsonObject& v) { return Raw(key, v.str()); }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  JsonObject& Raw(const std::string& key, const std::string& value) {
    if (!body_.empty()) body_ += ", ";
    body_ += "\"" + key + "\": " + value;
    return *this;
  }
  std::string body_;
};

void AddIngestJson(const IngestResult& r, JsonObject& j) {
  j.Int("inquiries", r.inquiries)
      .Num("per_cpu_second", r.per_cpu_second)
      .Num("per_cpu_second_first_tenth", r.per_cpu_second_first_tenth)
      .Num("per_cpu_second_last_tenth", r.per_cpu_second_last_tenth)
      .Num("detection_median_ms", r.detection_median_ms)
      .Num("detection_p99_ms", r.detection_p99_ms)
      .Num("detection_p99_ms_last_tenth", r.detection_p99_ms_last_tenth)
      .Int("detection_queries", r.detection_queries)
      .Num("max_rss_mib", r.max_rss_mib)
      .Num("rss_mib_at_half", r.rss_mib_at_half)
      .Int("graph_nodes", r.nodes)
      .Int("index_documents", r.index_documents)
      .Int("loop_closures", r.closures)
      .Int("rounds", r.rounds)
      .Num("wall_s", r.wall_s)
      .Num("process_cpu_s", r.process_cpu_s)
      .Num("generator_cpu_s", r.generator_cpu_s)
      .Num("mapper_cpu_s", r.mapper_cpu_s);
}

int Main(const Args& a) {
  FILE* human = a.json ? stderr : stdout;
  testing::TempDir work("mapper-bench");
  JsonObject json;
  json.Int("robots", static_cast<uint64_t>(a.robots))
      .Num("hz", a.hz)
      .Num("fleet_seconds", a.ingest_s)
      .Num("explore_seconds", a.explore_s)
      .Num("moving_tag_share_per_h", a.moving_tag_share)
      .Int("aisles", static_cast<uint64_t>(a.aisles))
      .Int("seed", a.seed)
      .Str("graph", a.graph);
  bool ok = true;
  if (a.ingest_s > 0) {
    {
      const testing::StreamingFleet fleet(FleetOptions(a, a.ingest_s));
      std::fprintf(human,
                   "fleet: %d robots at %.0f Hz, %zu inquiries over %.0f s of data; site of %d "
                   "aisles (%d open at the start, all after %.0f s), %zu tags, %.1f %% of them "
                   "moving per hour\n",
                   a.robots, a.hz, fleet.total_inquiries(), a.ingest_s, a.aisles, a.initial_aisles,
                   a.explore_s, fleet.tags().size(), 100 * a.moving_tag_share);
    }
    if (!a.no_baseline) {
      std::filesystem::create_directories(work.path() / "baseline");
      const IngestResult b = RunIngestForked(a, work.path() / "baseline", false, false, human);
      std::filesystem::remove_all(work.path() / "baseline");
      ok = ok && b.ok;
      JsonObject baseline;
      AddIngestJson(b, baseline);
      json.Obj("baseline", baseline);
    }
    std::filesystem::create_directories(work.path() / "ingest");
    const IngestResult r = RunIngestForked(a, work.path() / "ingest", true, true, human);
    ok = ok && r.ok;
    AddIngestJson(r, json);
    json.Int("tags", r.tags)
        .Int("moved_tags", r.moved_tags)
        .Int("open_aisles", static_cast<uint64_t>(r.open_aisles))
        .Int("visited_aisles", static_cast<uint64_t>(r.visited_aisles))
        .Num("disk_bytes_per_inquiry", Ratio(static_cast<double>(r.disk_bytes), r.inquiries))
        .Num("restart_s", r.restart_s)
        .Int("restart_inquiries_replayed", r.restart_inquiries)
        .Num("max_rss_mib_with_restart", r.max_rss_mib_with_restart);
  }

  if (a.sustained_s > 0) {
    SustainedSource source;
    MapperOptions options;
    options.config.method.graph = GraphOf(a);
    options.trajectory_nodes = a.trajectory_nodes;
    std::optional<testing::SyntheticFleet> live;
    std::optional<testing::StreamingFleet> stream;
    uint64_t expected_inquiries = 0;
    if (a.sustained_on_ingest_data && a.ingest_s > 0) {
      // The same fleet, longer: its first ingest_s are what the ingest stored; skip those.
      stream.emplace(FleetOptions(a, a.ingest_s + a.sustained_s));
      const uint64_t stored_seq = 2 * static_cast<uint64_t>(a.ingest_s * a.hz);
      for (const auto& name : stream->robot_names())
        source.last_seq[name] = 2 * stream->steps_per_robot();
      expected_inquiries =
          stream->total_inquiries() - stored_seq / 2 * stream->robot_names().size();
      source.next = [&stream, stored_seq]() {
        std::optional<RobotMessage> m;
        do {
          m = stream->Next();
        } while (m && m->seq <= stored_seq);
        return m;
      };
      source.stamp_offset_s = a.ingest_s;
      source.tags = &stream->tags();
      options.data_dir = (work.path() / "ingest" / "data").string();
      options.calibration_path = (work.path() / "ingest" / "synthetic.tfcal").string();
      for (size_t i = 0; i < stream->robot_names().size(); ++i)
        options.config.start_poses.push_back({stream->robot_names()[i], stream->start_poses()[i]});
    } else {
      testing::SyntheticFleetOptions o;
      o.robots = a.robots;
      o.loops = std::max(1, a.robots / 5);  // Five robots share each loop.
      o.inquiry_hz = a.hz;
      o.duration_s = a.sustained_s;
      live.emplace(testing::MakeSyntheticFleet(o));
      for (const auto& robot : live->robots) source.last_seq[robot.name] = robot.messages.size();
      expected_inquiries = live->inquiries();
      auto order = std::make_shared<std::vector<const RobotMessage*>>(live->GlobalOrder());
      source.next = [order, i = size_t{0}]() mutable -> std::optional<RobotMessage> {
        if (i >= order->size()) return std::nullopt;
        return *(*order)[i++];
      };
      source.tags = &live->tags;
      std::filesystem::create_directories(work.path() / "sustained");
      options.data_dir = (work.path() / "sustained" / "data").string();
      options.calibration_path = testing::WriteSyntheticCalibration(work.path() / "sustained");
      for (const auto& robot : live->robots)
        options.config.start_poses.push_back({robot.name, robot.start_pose});
    }
    const SustainedResult s = RunSustained(std::move(source), options);
    std::fprintf(
        human,
        "sustained over DDS%s: %d robots x %.0f Hz for %.0f s: %zu messages published, all "
        "acked: %s, %zu inquiries mapped of %llu; latency publish -> corrected pose: median "
        "%.1f ms, p99 %.1f ms, max %.1f ms (%zu samples); process CPU %.1f s in %.1f s; %llu "
        "rounds (last %.3f s)\n",
        stream ? " on the ingest's data" : "", a.robots, a.hz, a.sustained_s, s.published,
        s.all_acked ? "yes" : "NO", s.inquiries_mapped,
        static_cast<unsigned long long>(expected_inquiries), Percentile(s.latencies_ms, 0.5),
        Percentile(s.latencies_ms, 0.99), Percentile(s.latencies_ms, 1.0), s.latencies_ms.size(),
        s.cpu_s, s.wall_s, static_cast<unsigned long long>(s.rounds), s.last_round_s);
    // Where in the run the tail comes from: the worst latency per second of publishing.
    std::fprintf(human, "max latency per second of the run (ms):");
    for (double ms : s.max_latency_per_s_ms) std::fprintf(human, " %.0f", ms);
    std::fprintf(human, "\n");
    ok = ok && s.all_acked && s.inquiries_mapped == expected_inquiries;
    json.Num("sustained_seconds", a.sustained_s)
        .Bool("sustained_on_ingest_data", stream.has_value())
        .Bool("sustained_all_acked", s.all_acked)
        .Int("sustained_inquiries_mapped", s.inquiries_mapped)
        .Int("sustained_inquiries_expected", expected_inquiries)
        .Num("sustained_latency_median_ms", Percentile(s.latencies_ms, 0.5))
        .Num("sustained_latency_p99_ms", Percentile(s.latencies_ms, 0.99))
        .Num("sustained_latency_max_ms", Percentile(s.latencies_ms, 1.0))
        .Int("sustained_rounds", s.rounds);
  }
  json.Bool("ok", ok);
  if (a.json) std::printf("%s\n", json.str().c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace tagfleet::mapper

int main(int argc, char** argv) {
  tagfleet::mapper::Args a;
  CLI::App app{
      "mapper_bench: the mapper's ingest throughput, detection time, memory, disk and restart "
      "time on a long synthetic fleet generated on the fly, and its publish -> corrected pose "
      "latency over loopback DDS (docs/benchmarks.md, \"Mapper\")."};
  app.add_option("--robots", a.robots, "Robots in the fleet")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--hz", a.hz, "Inquiries (and odometry samples) per robot per second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--ingest-seconds", a.ingest_s,
                 "Seconds of fleet data for the in-process ingest runs (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sustained-seconds", a.sustained_s,
                 "Seconds of real-time publishing over DDS (0: no sustained run)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--explore-seconds", a.explore_s,
                 "Site: aisles keep opening (robots explore new ones) for this long, then robots "
                 "only revisit")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--moving-tag-share", a.moving_tag_share,
                 "Site: share of the tags that relocate to another shelf position per hour")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--aisles", a.aisles, "Site: aisles in the row (each lined with tags both sides)")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  app.add_option("--initial-aisles", a.initial_aisles, "Site: aisles open at the start")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  app.add_option("--aisle-length", a.aisle_length_m, "Site: length of an aisle, metres")
      ->capture_default_str()
      ->check(CLI::Range(2.0, 10000.0));
  app.add_option("--seed", a.seed, "Seed of the synthetic fleet")->capture_default_str();
  app.add_flag("--no-baseline", a.no_baseline,
               "Skip the ingest run without the background optimiser (only the run with it)");
  app.add_flag("--sustained-on-ingest-data", a.sustained_on_ingest_data,
               "The sustained run's mapper opens the data directory of the ingest run with the "
               "optimiser, and the streaming fleet goes on from where that run stopped (default: "
               "a fresh mapper and the small SyntheticFleet of earlier runs)");
  app.add_option("--graph", a.graph,
                 "Graph of the mapper: full (a node per inquiry) or places (docs/lifelong.md)")
      ->check(CLI::IsMember({"full", "places"}))
      ->capture_default_str();
  app.add_option("--trajectory-nodes", a.trajectory_nodes,
                 "Sustained phase: poses per published trajectory after a round (the mapper's "
                 "--trajectory-nodes; 100000 sends every pose, as before the bounded update)")
      ->check(CLI::Range(size_t{0}, tagfleet::transport::kMaxTrajectoryNodes))
      ->capture_default_str();
  app.add_flag("--json", a.json,
               "Print one JSON object of the results to stdout at the end; everything else goes "
               "to stderr");
  if (auto code = tagfleet::cli::Parse(app, argc, argv)) return *code;
  // The library's log lines go to stderr, so that stdout holds only the JSON object.
  if (a.json) spdlog::set_default_logger(spdlog::stderr_color_mt("mapper_bench"));
  spdlog::set_level(spdlog::level::warn);
  return tagfleet::mapper::Main(a);
}
