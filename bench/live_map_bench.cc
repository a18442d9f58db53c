// Serves a synthetic live map (docs/benchmarks.md, "Live map"): a warehouse of racks with
// --tags tags along them, --robots robots with full recent paths and as many loop closures as
// the page is sent at most, through the mapper's own routes (services/mapper/live_map_routes.h),
// until SIGTERM or SIGINT. bench/live_map_draw.sh points headless Chromium at it; not a test.
//
// live_map_bench [--tags 10000] [--robots 100] [--seed 1] --http-listen HOST:PORT
//                [--http-port-file FILE]
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/cli.h"
#include "services/mapper/live_map.h"
#include "services/mapper/mapper_http.h"

// After the Eigen users: see services/mapper/live_map_routes.h.
#include "http/server.h"

namespace tagfleet::mapper {
namespace {

struct BenchOptions {
  int tags = 10000;
  int robots = 100;
  uint32_t seed = 1;
};

// Racks 40 m long and 1 m deep, in rows 4 m apart and columns 46 m apart, as many as the tags
// need at about 3 tags per metre, laid out about square; robots in the aisles; loop closures
// between nearby poses of two robots, as a zero-displacement closure leaves them.
void Fill(const BenchOptions& o, LiveMap& live) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double rack_m = 40.0, row_pitch_m = 4.0, column_pitch_m = 46.0;
  const int per_rack = static_cast<int>(rack_m * 3.0);
  const int racks = std::max(1, (o.tags + per_rack - 1) / per_rack);
  const int columns = std::max(1, static_cast<int>(std::round(std::sqrt(racks / 11.5))));
  const int rows = (racks + columns - 1) / columns;
  auto rack_origin = [&](int rack) {
    return std::pair<double, double>{2.0 + (rack / rows) * column_pitch_m,
                                     (rack % rows) * row_pitch_m};
  };
  std::vector<io::LayoutRect> layout;
  for (int r = 0; r < racks; ++r) {
    const auto [x, y] = rack_origin(r);
    layout.push_back({"rack", x, y, x + rack_m, y + 1.0});
  }
  const double width_m = columns * column_pitch_m, height_m = rows * row_pitch_m;
  layout.push_back({"wall", 0.0, -2.0, width_m, -1.8});
  layout.push_back({"wall", 0.0, height_m, width_m, height_m + 0.2});
  live.SetLayout(std::move(layout));

  std::vector<transport::TagMapEntryMsg> tags;
  for (int i = 0; i < o.tags; ++i) {
    transport::TagMapEntryMsg e;
    e.epc = *slam::Epc::Parse(fmt::format("E2801160600002{:010X}", i));
    const auto [x, y] = rack_origin(i / per_rack);
    e.x_m = x + rack_m * unit(rng);
    e.y_m = y + unit(rng);
    const double s = 0.05 + 0.6 * unit(rng) * unit(rng);
    e.cov_xx_m2 = s * s * (1.0 + unit(rng));
    e.cov_yy_m2 = s * s;
    e.cov_xy_m2 = 0.3 * s * s * (unit(rng) - 0.5);
    e.n_reads = 1 + static_cast<uint32_t>(50 * unit(rng));
    e.last_robot = "r" + std::to_string(i % o.robots);
    e.map_version = 1;
    tags.push_back(std::move(e));
  }
  live.UpdateTags(tags);

  std::vector<transport::TrajectoryMsg> trajectories;
  for (int r = 0; r < o.robots; ++r) {
    transport::TrajectoryMsg t;
    t.robot = fmt::format("r{}", r);
    t.graph_version = 1;
    const auto [x0, y0] = rack_origin(r % racks);
    for (size_t k = 0; k < live.options().max_path_points; ++k) {
      t.nodes.stamps_s.push_back(static_cast<double>(k));
      t.nodes.poses.emplace_back(x0 + rack_m * (0.5 + 0.5 * std::sin(0.01 * k + r)),
                                 y0 + 2.5 + 0.4 * std::sin(0.1 * k), 0.0);
    }
    t.latest_stamp_s = static_cast<double>(t.nodes.size());
    t.latest_pose = t.nodes.poses.back();
    trajectories.push_back(std::move(t));
  }
  live.UpdateRobots(trajectories);
  std::vector<LiveLoopClosure> closures;
  for (size_t i = 0; i < live.options().max_loop_closures; ++i) {
    const transport::TrajectoryMsg& a = trajectories[i % trajectories.size()];
    const transport::TrajectoryMsg& b = trajectories[(i * 7 + 3) % trajectories.size()];
    const slam::Pose2& p = a.nodes.poses[(i * 13) % a.nodes.size()];
    closures.push_back(
        {a.robot, b.robot, p.x_m, p.y_m, p.x_m + unit(rng) - 0.5, p.y_m + unit(rng) - 0.5});
  }
  live.SetLoopClosures(std::move(closures), live.options().max_loop_closures);
  live.SetGraphVersion(1);
}

}  // namespace
}  // namespace tagfleet::mapper

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "live_map_bench: serves a synthetic live map (tags along racks, robots with paths, loop "
      "closures) with the mapper's live map routes until SIGTERM or SIGINT; "
      "bench/live_map_draw.sh measures the page drawing it."};
  mapper::BenchOptions bench;
  mapper::MapperOptions options;
  app.add_option("--tags", bench.tags, "Tags in the map")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app.add_option("--robots", bench.robots, "Robots")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--seed", bench.seed, "Random seed")->capture_default_str();
  app.add_option("--http-listen", options.http_listen, "HOST:PORT to serve on (port 0: any)")
      ->required();
  app.add_option("--http-port-file", options.http_port_file, "Receives the bound port");
  spdlog::level::level_enum log_level = spdlog::level::info;
  cli::AddLogLevelOption(app, &log_level);
  if (const auto exit_code = cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(log_level);

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  mapper::LiveMap live;
  mapper::Fill(bench, live);
  const telemetry::NodeTelemetry node("live_map_bench", transport::NodeKind::kMapper);
  // The page's routes only: no mapper core, so the trajectory API answers 503.
  StatusOr<std::unique_ptr<http::Server>> server =
      mapper::StartMapperHttp(options, live, node, [](std::span<const std::string>, bool) {
        return std::optional<std::vector<transport::TrajectoryMsg>>();
      });
  if (!server.ok()) {
    std::fprintf(stderr, "live_map_bench: %s\n", server.status().ToString().c_str());
    return server.status().code() == StatusCode::kInvalidArgument ? cli::kExitUsage
                                                                  : cli::kExitFailure;
  }
  spdlog::info("live_map_bench: {} tags, {} robots at http://{}/", live.num_tags(), bench.robots,
               (*server)->bound_address().ToString());
  int received = 0;
  sigwait(&signals, &received);
  (*server)->Stop();
  return cli::kExitOk;
}
