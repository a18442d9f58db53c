// Mapper benchmark (docs/benchmarks.md, "Mapper"); not a test.
//  1. Ingest: a synthetic fleet fed to the mapper library in-process (store + sequencer +
//     pipeline with loop-closure detection on every inquiry), as fast as possible, on the
//     calling thread (plus the store's sync thread), without and with background optimisation.
//  2. Sustained: the same fleet published over loopback DDS in real time (every robot at its
//     inquiry rate) to a MapperService in this process; checks that every message is
//     acknowledged (no loss) and measures publish -> corrected-pose latency: from writing an
//     inquiry to receiving a trajectory sample of that robot whose latest pose covers its stamp.
//
// mapper_bench [--robots 100] [--hz 10] [--ingest-seconds 30] [--sustained-seconds 20]
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <thread>

#include "services/mapper/mapper_core.h"
#include "services/mapper/mapper_service.h"
#include "services/mapper/optimizer_loop.h"
#include "services/mapper/testing/feed.h"
#include "services/mapper/testing/fleet_client.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"

namespace tagfleet::mapper {
namespace {

using Clock = std::chrono::steady_clock;

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

MapperConfig ConfigWithStarts(const testing::SyntheticFleet& fleet) {
  MapperConfig c;
  for (const auto& r : fleet.robots) c.start_poses.push_back({r.name, r.start_pose});
  return c;
}

struct IngestResult {
  double wall_s = 0, cpu_s = 0;
  size_t inquiries = 0, closures = 0, rounds = 0;
  double detection_median_ms = 0, detection_p99_ms = 0;
};

IngestResult RunIngest(const testing::SyntheticFleet& fleet, bool optimize) {
  testing::TempDir dir("mapper-bench");
  MapperOptions options;
  options.data_dir = (dir.path() / "data").string();
  options.calibration_path = testing::WriteSyntheticCalibration(dir.path());
  options.config = ConfigWithStarts(fleet);
  auto setup = PrepareDataDir(options);
  if (!setup.ok()) {
    std::fprintf(stderr, "%s\n", setup.status().ToString().c_str());
    std::exit(1);
  }
  CoreOptions core_options;
  core_options.sync_interval_s = 0.010;
  auto core = MapperCore::Open(*setup, core_options);
  if (!core.ok()) std::exit(1);
  OptimizerLoop loop(**core, OptimizerLoopOptions{}, nullptr);
  if (optimize) loop.Start();
  const auto order = fleet.GlobalOrder();
  const double cpu0 = CpuSeconds();
  const auto t0 = Clock::now();
  for (const RobotMessage* m : order) testing::OfferAndApply(**core, *m, fleet.tags);
  IngestResult r;
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = CpuSeconds() - cpu0;
  loop.Stop();
  const CoreStats s = (*core)->Stats();
  r.inquiries = s.inquiries_applied;
  r.closures = s.loop_closures;
  r.rounds = loop.stats().rounds;
  std::vector<double> det = (*core)->PipelineStats().detection_seconds;
  for (double& d : det) d *= 1e3;
  r.detection_median_ms = Percentile(det, 0.5);
  r.detection_p99_ms = Percentile(det, 0.99);
  return r;
}

struct SustainedResult {
  size_t published = 0;
  bool all_acked = false;
  size_t inquiries_mapped = 0;
  std::vector<double> latencies_ms;
  std::vector<double> max_latency_per_s_ms;  // Worst latency of the inquiries sent in second k.
  double cpu_s = 0, wall_s = 0;
  uint64_t rounds = 0;
  double last_round_s = 0;
};

SustainedResult RunSustained(const testing::SyntheticFleet& fleet) {
  testing::TempDir dir("mapper-bench-dds");
  MapperOptions options;
  options.data_dir = (dir.path() / "data").string();
  options.calibration_path = testing::WriteSyntheticCalibration(dir.path());
  options.config = ConfigWithStarts(fleet);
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
  auto client = testing::FleetClient::Create(options.dds_domain, options.partition, &fleet.tags);
  if (!client.ok() || !(*client)->WaitForMapper(std::chrono::seconds(10)).ok()) std::exit(1);
  auto& c = **client;
  c.keep_log = true;

  const auto order = fleet.GlobalOrder();
  // Per robot: (stamp, publish time) of each inquiry.
  std::map<std::string, std::vector<std::pair<double, Clock::time_point>>> sent;
  SustainedResult r;
  const double cpu0 = CpuSeconds();
  const auto t0 = Clock::now();
  size_t next = 0;
  while (next < order.size()) {
    const double now_s = std::chrono::duration<double>(Clock::now() - t0).count();
    while (next < order.size() && order[next]->stamp_s() <= now_s) {
      const RobotMessage& m = *order[next++];
      if (!c.Publish(m).ok()) std::fprintf(stderr, "publish failed\n");
      if (m.is_inquiry()) sent[m.robot()].emplace_back(m.stamp_s(), Clock::now());
      ++r.published;
    }
    c.Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  bool acked = true;
  for (const auto& robot : fleet.robots)
    acked = acked && c.WaitForAck(robot.name, robot.messages.size(), (*service)->incarnation(),
                                  std::chrono::seconds(30));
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
  r.inquiries_mapped = s.core.inquiries_applied;
  r.rounds = s.optimizer.rounds;
  r.last_round_s = s.optimizer.last_round_s;
  (void)(*service)->Stop(false);
  return r;
}

}  // namespace
}  // namespace tagfleet::mapper

int main(int argc, char** argv) {
  using namespace tagfleet::mapper;
  int robots = 100;
  double hz = 10.0, ingest_s = 30.0, sustained_s = 20.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--robots")) robots = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--hz")) hz = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--ingest-seconds")) ingest_s = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--sustained-seconds")) sustained_s = std::atof(argv[i + 1]);
  }
  spdlog::set_level(spdlog::level::warn);
  testing::SyntheticFleetOptions o;
  o.robots = robots;
  o.loops = std::max(1, robots / 5);  // Five robots share each loop.
  o.inquiry_hz = hz;
  o.duration_s = std::max(ingest_s, 1.0);
  const testing::SyntheticFleet fleet = testing::MakeSyntheticFleet(o);
  std::printf("fleet: %d robots at %.0f Hz, %zu inquiries over %.0f s of data, %zu tags\n", robots,
              hz, fleet.inquiries(), ingest_s, fleet.tags.size());
  for (bool optimize : {false, true}) {
    if (ingest_s <= 0) break;
    const IngestResult r = RunIngest(fleet, optimize);
    std::printf(
        "ingest%s: %zu inquiries in %.2f s wall, %.2f s CPU: %.0f inquiries/s wall, %.0f per "
        "CPU-second; detection median %.3f ms, p99 %.3f ms; %zu loop closures; %zu rounds\n",
        optimize ? " + background optimisation" : "", r.inquiries, r.wall_s, r.cpu_s,
        r.inquiries / r.wall_s, r.inquiries / r.cpu_s, r.detection_median_ms, r.detection_p99_ms,
        r.closures, r.rounds);
  }
  o.duration_s = sustained_s;
  const testing::SyntheticFleet live = testing::MakeSyntheticFleet(o);
  const SustainedResult s = RunSustained(live);
  std::printf(
      "sustained over DDS: %d robots x %.0f Hz for %.0f s: %zu messages published, all acked: "
      "%s, %zu inquiries mapped of %zu; latency publish -> corrected pose: median %.1f ms, p99 "
      "%.1f ms, max %.1f ms (%zu samples); process CPU %.1f s in %.1f s; %llu rounds (last %.3f "
      "s)\n",
      robots, hz, sustained_s, s.published, s.all_acked ? "yes" : "NO", s.inquiries_mapped,
      live.inquiries(), Percentile(s.latencies_ms, 0.5), Percentile(s.latencies_ms, 0.99),
      Percentile(s.latencies_ms, 1.0), s.latencies_ms.size(), s.cpu_s, s.wall_s,
      static_cast<unsigned long long>(s.rounds), s.last_round_s);
  // Where in the run the tail comes from: the worst latency per second of publishing.
  std::printf("max latency per second of the run (ms):");
  for (double ms : s.max_latency_per_s_ms) std::printf(" %.0f", ms);
  std::printf("\n");
  return s.all_acked && s.inquiries_mapped == live.inquiries() ? 0 : 1;
}
