// Pose-graph optimisation time per public benchmark file (loading excluded).
//
//   build/bin/pose_graph_bench   # or TAGFLEET_POSEGRAPH_DIR=DIR for other graphs
//
// For every *.g2o / *.graph file in the folder (default the repository's tests/data/posegraph; none:
// nothing runs) two timings with the CLI's defaults: "optimize" is the Ceres solve alone from the
// orientation-first start, "init+optimize" adds computing that start. Counters: cpu_ms (process
// CPU time, all threads), init_ms, final_chi2, iterations (Levenberg–Marquardt steps).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "io/g2o_format.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"

namespace tagfleet {
namespace {

constexpr slam::InitMethod kInit = slam::kDefaultInitMethod;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// CPU time of the whole process (all threads), which on a shared machine is a steadier measure of
// the work than wall time.
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

void SetCpuCounter(benchmark::State& state, double cpu_s) {
  state.counters["cpu_ms"] = benchmark::Counter(1e3 * cpu_s, benchmark::Counter::kAvgIterations);
}

void Report(benchmark::State& state, const slam::OptimizerSummary& s, double init_s) {
  state.counters["final_chi2"] = s.final_chi2;
  state.counters["iterations"] = s.iterations;
  state.counters["init_ms"] = 1e3 * init_s;
  if (!s.usable) state.SkipWithError(("unusable solution: " + s.message).c_str());
}

void BM_Optimize(benchmark::State& state, const slam::PoseGraph& loaded) {
  slam::PoseGraph initialised = loaded;
  const auto t0 = std::chrono::steady_clock::now();
  if (!slam::Initialize(initialised, kInit).ok()) {
    state.SkipWithError("initialisation failed");
    return;
  }
  const double init_s = Seconds(t0);
  slam::OptimizerSummary last;
  double cpu_s = 0.0;
  for (auto _ : state) {
    slam::PoseGraph graph = initialised;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ProcessCpuSeconds();
    const StatusOr<slam::OptimizerSummary> s = slam::Optimize(graph, slam::OptimizerOptions{});
    cpu_s += ProcessCpuSeconds() - cpu_start;
    state.SetIterationTime(Seconds(start));
    if (!s.ok()) {
      state.SkipWithError(s.status().message().c_str());
      return;
    }
    last = *s;
  }
  SetCpuCounter(state, cpu_s);
  Report(state, last, init_s);
}

void BM_InitAndOptimize(benchmark::State& state, const slam::PoseGraph& loaded) {
  slam::OptimizerSummary last;
  double init_s = 0.0, cpu_s = 0.0;
  for (auto _ : state) {
    slam::PoseGraph graph = loaded;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ProcessCpuSeconds();
    if (!slam::Initialize(graph, kInit).ok()) {
      state.SkipWithError("initialisation failed");
      return;
    }
    init_s = Seconds(start);
    const StatusOr<slam::OptimizerSummary> s = slam::Optimize(graph, slam::OptimizerOptions{});
    cpu_s += ProcessCpuSeconds() - cpu_start;
    state.SetIterationTime(Seconds(start));
    if (!s.ok()) {
      state.SkipWithError(s.status().message().c_str());
      return;
    }
    last = *s;
  }
  SetCpuCounter(state, cpu_s);
  Report(state, last, init_s);
}

// With --benchmark_repetitions: the fastest repetition, the one least disturbed by other load on
// a shared machine.
double MinOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// Graphs live for the whole run; benchmarks hold references.
std::vector<slam::PoseGraph>& LoadedGraphs() {
  static std::vector<slam::PoseGraph> graphs;
  return graphs;
}

void RegisterDatasets() {
  const char* env = std::getenv("TAGFLEET_POSEGRAPH_DIR");
  const std::filesystem::path dir = env ? env : TAGFLEET_POSEGRAPH_DEFAULT_DIR;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "pose_graph_bench: %s is not a folder; nothing to run\n", dir.c_str());
    return;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto ext = entry.path().extension();
    if (entry.is_regular_file() && (ext == ".g2o" || ext == ".graph")) files.push_back(entry);
  }
  std::sort(files.begin(), files.end());
  LoadedGraphs().reserve(files.size());
  for (const auto& path : files) {
    StatusOr<io::PoseGraphFile> file = io::ReadPoseGraphFile(path);
    if (!file.ok()) {
      std::fprintf(stderr, "pose_graph_bench: skipping %s\n", file.status().message().c_str());
      continue;
    }
    const slam::PoseGraph& graph = LoadedGraphs().emplace_back(std::move(file->graph));
    const std::string name = path.stem().string();
    benchmark::RegisterBenchmark(("optimize/" + name).c_str(), BM_Optimize, graph)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->ComputeStatistics("min", MinOf);
    benchmark::RegisterBenchmark(("init+optimize/" + name).c_str(), BM_InitAndOptimize, graph)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->ComputeStatistics("min", MinOf);
  }
}

}  // namespace
}  // namespace tagfleet

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  tagfleet::RegisterDatasets();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
