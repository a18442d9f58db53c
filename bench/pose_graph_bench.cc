// Pose-graph optimisation time per public benchmark file (loading excluded).
//
//   TAGFLEET_POSEGRAPH_DIR=/work/shared/datasets/posegraph build/bin/pose_graph_bench
//
// For every *.g2o / *.graph file in the folder (default /work/shared/datasets/posegraph; none:
// nothing runs) two timings with the CLI's defaults: "optimize" is the Ceres solve alone from the
// orientation-first start, "init+optimize" adds computing that start.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "io/g2o_format.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"

namespace tagfleet {
namespace {

constexpr slam::InitMethod kInit = slam::InitMethod::kOrientationFirst;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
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
  for (auto _ : state) {
    slam::PoseGraph graph = initialised;
    const auto start = std::chrono::steady_clock::now();
    const StatusOr<slam::OptimizerSummary> s = slam::Optimize(graph, slam::OptimizerOptions{});
    state.SetIterationTime(Seconds(start));
    if (!s.ok()) {
      state.SkipWithError(s.status().message().c_str());
      return;
    }
    last = *s;
  }
  Report(state, last, init_s);
}

void BM_InitAndOptimize(benchmark::State& state, const slam::PoseGraph& loaded) {
  slam::OptimizerSummary last;
  double init_s = 0.0;
  for (auto _ : state) {
    slam::PoseGraph graph = loaded;
    const auto start = std::chrono::steady_clock::now();
    if (!slam::Initialize(graph, kInit).ok()) {
      state.SkipWithError("initialisation failed");
      return;
    }
    init_s = Seconds(start);
    const StatusOr<slam::OptimizerSummary> s = slam::Optimize(graph, slam::OptimizerOptions{});
    state.SetIterationTime(Seconds(start));
    if (!s.ok()) {
      state.SkipWithError(s.status().message().c_str());
      return;
    }
    last = *s;
  }
  Report(state, last, init_s);
}

// Graphs live for the whole run; benchmarks hold references.
std::vector<slam::PoseGraph>& LoadedGraphs() {
  static std::vector<slam::PoseGraph> graphs;
  return graphs;
}

void RegisterDatasets() {
  const char* env = std::getenv("TAGFLEET_POSEGRAPH_DIR");
  const std::filesystem::path dir = env ? env : "/work/shared/datasets/posegraph";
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
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("init+optimize/" + name).c_str(), BM_InitAndOptimize, graph)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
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
