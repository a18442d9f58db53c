// `tagfleet optimize-g2o`: optimise a g2o or TORO pose-graph file and report χ².
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io/g2o_format.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"
#include "tools/command_registry.h"

namespace tagfleet::tools {
namespace {

struct OptimizeG2oOptions {
  std::string input;
  std::string output;
  std::string init = slam::InitMethodName(slam::kDefaultInitMethod);
  bool json = false;
  int max_iterations = 100;
  double max_seconds = 0.0;
  std::string loop_closure_loss = "none";
  double loss_scale = 1.0;
  double initial_trust_region_radius = slam::OptimizerOptions{}.initial_trust_region_radius;
  bool quiet = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int Run(const OptimizeG2oOptions& opts) {
  // "file" is the CLI's name for the estimates as read.
  const std::optional<slam::InitMethod> init =
      opts.init == "file" ? slam::InitMethod::kAsGiven : slam::ParseInitMethod(opts.init);
  if (!init || (*init == slam::InitMethod::kAsGiven && opts.init != "file")) {
    fmt::print(stderr,
               "optimize-g2o: --init must be file, odometry, spanning-tree or "
               "orientation-first, not '{}'\n",
               opts.init);
    return 2;
  }
  const std::optional<slam::LossKind> loss = slam::ParseLossKind(opts.loop_closure_loss);
  if (!loss) {
    fmt::print(stderr,
               "optimize-g2o: --loop-closure-loss must be none, huber or cauchy, not '{}'\n",
               opts.loop_closure_loss);
    return 2;
  }
  if (opts.max_seconds < 0.0) {
    fmt::print(stderr, "optimize-g2o: --max-seconds must be >= 0\n");
    return 2;
  }
  slam::OptimizerOptions optimizer;
  optimizer.max_iterations = opts.max_iterations;
  if (opts.max_seconds > 0.0) optimizer.max_seconds = opts.max_seconds;
  optimizer.loop_closure_loss = {*loss, opts.loss_scale};
  optimizer.initial_trust_region_radius = opts.initial_trust_region_radius;
  if (const Status valid = optimizer.Validate(); !valid.ok()) {
    fmt::print(stderr, "optimize-g2o: {}\n", valid.message());
    return 2;
  }

  if (!opts.quiet) fmt::print(stderr, "reading {}\n", opts.input);
  StatusOr<io::PoseGraphFile> file = io::ReadPoseGraphFile(opts.input);
  if (!file.ok()) {
    fmt::print(stderr, "{}\n", file.status().message());
    return 1;
  }
  slam::PoseGraph& graph = file->graph;
  const double file_chi2 = slam::TotalChi2(graph);

  const auto init_start = std::chrono::steady_clock::now();
  if (const Status s = slam::Initialize(graph, *init); !s.ok()) {
    fmt::print(stderr, "{}: {}\n", opts.input, s.message());
    return 1;
  }
  const double init_seconds = SecondsSince(init_start);

  // Progress for long runs only: at most one line every half second.
  double last_print_s = 0.0;
  if (!opts.quiet) {
    optimizer.progress = [&last_print_s](const slam::OptimizerProgress& p) {
      if (p.elapsed_s - last_print_s < 0.5) return;
      last_print_s = p.elapsed_s;
      fmt::print(stderr, "iteration {}: cost {:.6f}, {:.2f} s\n", p.iteration, p.cost, p.elapsed_s);
    };
  }
  StatusOr<slam::OptimizerSummary> summary = slam::Optimize(graph, optimizer);
  if (!summary.ok()) {
    fmt::print(stderr, "optimize-g2o: {}\n", summary.status().message());
    return 1;
  }
  const slam::OptimizerSummary& s = *summary;

  if (!opts.output.empty()) {
    if (const Status w = io::WriteG2o(graph, opts.output); !w.ok()) {
      fmt::print(stderr, "{}\n", w.message());
      return 1;
    }
  }

  const size_t odometry = graph.NumEdgesOfKind(slam::EdgeKind::kOdometry);
  const size_t loops = graph.NumEdgesOfKind(slam::EdgeKind::kLoopClosure);
  const size_t priors = graph.NumEdgesOfKind(slam::EdgeKind::kPrior);
  const bool robust = optimizer.loop_closure_loss.kind != slam::LossKind::kNone;
  if (opts.json) {
    nlohmann::json j = {
        {"file", opts.input},
        {"format", file->format},
        {"vertices", graph.num_nodes()},
        {"file_vertices", file->num_file_vertices},
        {"edges", graph.num_edges()},
        {"odometry_edges", odometry},
        {"loop_closure_edges", loops},
        {"prior_edges", priors},
        {"components", graph.NumComponents()},
        {"init", opts.init},
        {"init_seconds", init_seconds},
        {"file_chi2", file_chi2},
        {"initial_chi2", s.initial_chi2},
        {"final_chi2", s.final_chi2},
        {"iterations", s.iterations},
        {"seconds", s.seconds},
        {"usable", s.usable},
        {"converged", s.converged},
        {"message", s.message},
    };
    if (robust) {
      j["initial_robust_cost"] = s.initial_robust_cost;
      j["final_robust_cost"] = s.final_robust_cost;
    }
    if (!opts.output.empty()) j["out"] = opts.output;
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print(
        "{}: {} vertices ({} from the file), {} edges ({} odometry, {} loop closure, {} "
        "prior), {} component{}\n",
        opts.input, graph.num_nodes(), file->num_file_vertices, graph.num_edges(), odometry, loops,
        priors, graph.NumComponents(), graph.NumComponents() == 1 ? "" : "s");
    fmt::print("file chi2:         {:.6f}\n", file_chi2);
    fmt::print("initialisation:    {} ({:.3f} s)\n", opts.init, init_seconds);
    fmt::print("initial chi2:      {:.6f}\n", s.initial_chi2);
    fmt::print("final chi2:        {:.6f}\n", s.final_chi2);
    if (robust) {
      fmt::print("robust cost:       {:.6f} -> {:.6f}\n", s.initial_robust_cost,
                 s.final_robust_cost);
    }
    fmt::print("iterations:        {}\n", s.iterations);
    fmt::print("optimisation time: {:.3f} s\n", s.seconds);
    fmt::print("solver:            {}{}\n", s.usable ? "" : "UNUSABLE: ", s.message);
    if (!opts.output.empty()) fmt::print("wrote {}\n", opts.output);
  }
  return s.usable ? 0 : 1;
}

const CommandRegistration kReg("optimize-g2o", [](CLI::App& app) {
  app.description(
      "Optimise a 2-D pose graph (g2o VERTEX_SE2/EDGE_SE2 or TORO VERTEX2/EDGE2) with Ceres and "
      "report vertex and edge counts, initial and final chi2 (g2o's convention), iterations and "
      "optimisation seconds.");
  auto opts = std::make_shared<OptimizeG2oOptions>();
  app.add_option("IN", opts->input, "pose-graph file")->required();
  app.add_option("--out", opts->output, "write the optimised graph here (g2o format)");
  app.add_option("--init", opts->init,
                 "initial guess: file (as read; edges-only files are odometry-composed), "
                 "odometry, spanning-tree, orientation-first")
      ->capture_default_str();
  app.add_flag("--json", opts->json, "print one JSON object instead of text");
  app.add_option("--max-iterations", opts->max_iterations, "Levenberg-Marquardt iterations")
      ->capture_default_str();
  app.add_option("--max-seconds", opts->max_seconds, "solver time budget (0: none)");
  app.add_option("--loop-closure-loss", opts->loop_closure_loss,
                 "robust loss on loop closures: none, huber, cauchy")
      ->capture_default_str();
  app.add_option("--loss-scale", opts->loss_scale,
                 "robust loss scale in standard deviations (sqrt of chi2)")
      ->capture_default_str();
  app.add_option("--initial-trust-region-radius", opts->initial_trust_region_radius,
                 "Levenberg-Marquardt starts with damping 1/radius (Ceres' default is 1e4)")
      ->capture_default_str();
  app.add_flag("--quiet", opts->quiet, "no progress lines on stderr");
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
