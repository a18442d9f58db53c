// `tagfleet evaluate`: the paper's method on one dataset folder: combined fingerprints, loop
// closures with calibrated covariances, pose-graph optimisation, and (with ground truth) the
// residuals of odometry and estimate.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/calibration_file.h"
#include "io/dataset.h"
#include "io/g2o_format.h"
#include "io/tag_map_csv.h"
#include "io/text_file.h"
#include "method/evaluation.h"
#include "method/evaluation_output.h"
#include "method/method_config.h"
#include "method/method_config_schema.h"
#include "method/progress_bar.h"
#include "method/site_plan_reader.h"
#include "method/start_priors.h"
#include "method/tag_mapping.h"
#include "tools/command_registry.h"

namespace tagfleet::tools {
namespace {

struct EvaluateCommandOptions {
  std::string dataset;
  std::string calibration;
  std::string out;
  method::MethodConfig config = method::RecommendedConfig();
  method::AddedFlags method_flags;
  bool quiet = false;
  bool no_closure_guard = false;
  std::string closure_selection;
  method::OutlierInjectionOptions injection;
  std::string outlier_kind = "mixed";
  bool no_tags = false;
  std::string site_plan;
  std::vector<std::string> start_poses;
  method::StartPriors start;
  std::string write_graph;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int Run(EvaluateCommandOptions& o) {
  method::MethodConfig& config = o.config;
  std::set<std::string> given = o.method_flags.Given();
  method::ApplyVariantDefaults(config, given);
  if (!o.closure_selection.empty())
    config.closure_selection = *method::ParseClosureSelection(o.closure_selection);
  if (o.no_closure_guard) config.closure_selection = method::ClosureSelection::kNone;
  if (config.variant == method::MethodVariant::kPaper && !o.closure_selection.empty() &&
      config.closure_selection != method::ClosureSelection::kNone) {
    fmt::print(stderr,
               "evaluate: the paper's method keeps every loop closure: drop --closure-selection "
               "or --method paper\n");
    return 2;
  }
  if (const Status v = config.Validate(); !v.ok()) {
    fmt::print(stderr, "evaluate: {}\n", v.message());
    return 2;
  }
  StatusOr<io::CalibrationSet> calibration = io::ReadCalibrationFile(o.calibration);
  if (!calibration.ok()) {
    fmt::print(stderr, "evaluate: {}\n", calibration.status().message());
    return 1;
  }
  StatusOr<const io::CalibrationModel*> model = method::FindModel(*calibration, config);
  if (!model.ok()) {
    fmt::print(stderr, "evaluate: {}: {}\n", o.calibration, model.status().message());
    return 1;
  }
  if (std::abs((*model)->exclusion_m - config.exclusion_m) > 1e-9)
    fmt::print(stderr,
               "evaluate: warning: the model was calibrated with exclusion {} m, this run uses {} "
               "m, so its candidates differ from the training pairs\n",
               (*model)->exclusion_m, config.exclusion_m);

  // The site plan and the start pose are read before the long part of the run, so that a typo
  // fails at once.
  std::shared_ptr<const slam::SitePlan> plan;
  if (!o.site_plan.empty()) {
    StatusOr<slam::SitePlan> read = method::ReadSitePlan(o.site_plan);
    if (!read.ok()) {
      fmt::print(stderr, "evaluate: --site-plan: {}\n", read.status().message());
      return 1;
    }
    plan = std::make_shared<const slam::SitePlan>(std::move(read).value());
  }
  if (StatusOr<std::vector<io::StartPose>> parsed = method::ParseStartPoses(o.start_poses);
      parsed.ok()) {
    o.start.poses = std::move(parsed).value();
  } else {
    fmt::print(stderr, "evaluate: --start-pose: {}\n", parsed.status().message());
    return 2;
  }
  if (const Status s = o.start.Validate(); !s.ok()) {
    fmt::print(stderr, "evaluate: {}\n", s.message());
    return 2;
  }

  if (!o.quiet) fmt::print(stderr, "reading dataset {}\n", o.dataset);
  StatusOr<io::Dataset> dataset = io::ReadDataset(o.dataset);
  if (!dataset.ok()) {
    fmt::print(stderr, "evaluate: {}\n", dataset.status().message());
    return 1;
  }
  if (const Status s = method::CheckStartPoseRobots(o.start.poses, dataset->Robots()); !s.ok()) {
    fmt::print(stderr, "evaluate: --start-pose: {} {}\n", o.dataset, s.message());
    return 2;
  }
  if (!o.quiet)
    fmt::print(stderr, "{} robot(s), antennas {}, {} inquiries; {}\n", dataset->Robots().size(),
               fmt::join(dataset->antenna_names, ", "), dataset->inquiries.size(),
               config.Describe());
  // The measures multiply over antennas (docs/method.md), so an antenna that never detects
  // anything makes every similarity zero: say so rather than silently find no loop closure.
  std::vector<size_t> detecting(dataset->antenna_names.size(), 0);
  for (const slam::Inquiry& inquiry : dataset->inquiries)
    for (size_t a = 0; a < inquiry.fingerprint.antennas.size() && a < detecting.size(); ++a)
      if (!inquiry.fingerprint.antennas[a].empty()) ++detecting[a];
  for (size_t a = 0; a < detecting.size(); ++a)
    if (detecting[a] == 0)
      fmt::print(stderr,
                 "evaluate: warning: antenna '{}' detected no tag in any of the {} inquiries; "
                 "similarities are products over antennas, so no loop closure can be found. "
                 "Remove that antenna from the dataset.\n",
                 dataset->antenna_names[a], dataset->inquiries.size());

  // Progress for long runs only: at most one line every half second.
  const auto start = std::chrono::steady_clock::now();
  double last_print_s = 0.0;
  method::EvaluateProgress progress;
  if (!o.quiet) {
    progress.feed = [&](size_t done, size_t total) {
      const double t = SecondsSince(start);
      if (t - last_print_s < 0.5 && done < total) return;
      last_print_s = t;
      fmt::print(stderr, "building the graph: {:3.0f}% ({:.1f} s)\n", 100.0 * done / total, t);
    };
    progress.optimizer = [&](const slam::OptimizerProgress& p) {
      const double t = SecondsSince(start);
      if (t - last_print_s < 0.5) return;
      last_print_s = t;
      fmt::print(stderr, "optimising: iteration {}, cost {:.6g} ({:.1f} s)\n", p.iteration, p.cost,
                 t);
    };
  }
  o.injection.kind = *method::ParseOutlierKind(o.outlier_kind);
  StatusOr<method::EvaluationResult> result =
      method::Evaluate(*dataset, *calibration, config, progress, o.injection, o.start);
  if (!result.ok()) {
    fmt::print(stderr, "evaluate: {}: {}\n", o.dataset, result.status().message());
    return 1;
  }
  if (!result->mirror.warning.empty())
    fmt::print(stderr, "evaluate: warning: {}\n", result->mirror.warning);
  const method::EvaluationInputs inputs{o.dataset, o.calibration, dataset->antenna_names};
  if (const Status w = method::WriteEvaluation(*result, inputs, o.out); !w.ok()) {
    fmt::print(stderr, "evaluate: {}\n", w.message());
    return 1;
  }
  if (!o.write_graph.empty()) {
    if (const Status w = io::WriteG2o(*result->graph, o.write_graph); !w.ok()) {
      fmt::print(stderr, "evaluate: --write-graph: {}\n", w.message());
      return 1;
    }
  }
  fmt::print("{}", method::FormatEvaluationSummary(*result));
  fmt::print("wrote {}/{{{}, {}, {}}}\n", o.out, method::kEstimatedFile, method::kLoopClosuresFile,
             method::kMetricsFile);
  // The second mapping pass along the estimate, when the calibration has a detection model.
  if (o.no_tags) return 0;
  const slam::DetectionModel& detection = calibration->detection_model;
  if (detection.empty() ||
      detection.num_antennas() != static_cast<int>(dataset->antenna_names.size())) {
    if (!o.quiet)
      fmt::print(stderr, "no tag map: {} has no detection model for these antennas\n",
                 o.calibration);
    return 0;
  }
  std::map<std::string, slam::Trajectory> trajectories;
  for (const auto& r : result->estimates) trajectories[r.robot] = r.trajectory;
  slam::TagMapOptions tag_options;
  // With --start-pose the solve had its priors: the estimate, and so the tags, are in their frame.
  if (plan) tag_options.posterior.site_plan = plan;
  if (!o.quiet)
    fmt::print(stderr, "mapping {} tags along the estimate (covariance scale {})...\n",
               dataset->tags.size(),
               method::DescribeCovarianceScale(tag_options.posterior, detection));
  std::optional<method::ProgressBar> bar;
  if (!o.quiet) bar.emplace(stderr, "tags");
  // The trajectory's uncertainty between the kept loop closures goes into the tag covariances.
  method::TrajectoryUncertainty uncertainty;
  uncertainty.noise = method::ChainNoiseOf(calibration->motion_noise);
  for (const method::ClosureReport& c : result->closures) {
    if (!c.rejected_reason.empty()) continue;
    uncertainty.anchors.push_back({c.query_robot, c.query_stamp_s});
    uncertainty.anchors.push_back({c.match_robot, c.match_stamp_s});
  }
  StatusOr<std::vector<io::TagMapRow>> rows = method::MapTags(
      *dataset, trajectories, detection, tag_options,
      [&](size_t done, size_t total) {
        if (bar) bar->Update(done, total);
      },
      &uncertainty);
  if (bar) bar->Finish();
  if (!rows.ok()) {
    fmt::print(stderr, "evaluate: tag map: {}\n", rows.status().message());
    return 1;
  }
  const std::filesystem::path tags_file = std::filesystem::path(o.out) / "tags_estimated.csv";
  if (const Status w = io::WriteTagMapCsv(tags_file, *rows); !w.ok()) {
    fmt::print(stderr, "evaluate: {}\n", w.message());
    return 1;
  }
  fmt::print("wrote {} ({} tags)\n", tags_file.string(), rows->size());
  if (dataset->tag_truth.empty()) return 0;
  // An estimated map's frame is arbitrary: the tags move with the trajectory's rigid alignment.
  const auto align = method::JointAlignment(*dataset, trajectories);
  const method::TagErrorMetrics m =
      method::EvaluateTags(*rows, *dataset, align.value_or(slam::Pose2()));
  nlohmann::json metrics = method::MetricsJson(*result, inputs);
  metrics["tags"] = method::TagErrorJson(m, align.has_value());
  if (const Status w = io::WriteTextFileAtomically(
          std::filesystem::path(o.out) / method::kMetricsFile, metrics.dump(2) + "\n");
      !w.ok()) {
    fmt::print(stderr, "evaluate: {}\n", w.message());
    return 1;
  }
  fmt::print(
      "tag error: mean {:.3f} m, median {:.3f} m, p90 {:.3f} m; inside 95% ellipse {:.1f}% ({} "
      "tags); unplaced {}; mean 95% radius {:.3f} m ({:.2f} x mean error)\n",
      m.mean_m, m.median_m, m.p90_m, 100.0 * m.inside_95, m.num_compared, m.unplaced,
      m.mean_radius95_m, m.radius_to_error);
  return 0;
}

const CommandRegistration kReg("evaluate", [](CLI::App& app) {
  app.description(
      "Estimate the trajectories of a dataset folder (any number of robots) with RFID loop "
      "closure and write OUT/estimated.csv, OUT/loop_closures.csv and OUT/metrics.json. "
      "Defaults are the configuration the sweep recommends (docs/method.md).");
  auto opts = std::make_shared<EvaluateCommandOptions>();
  app.add_option("--dataset", opts->dataset, "Dataset folder")->required();
  app.add_option("--calibration", opts->calibration, "Calibration file (tagfleet calibrate)")
      ->required();
  app.add_option("--out", opts->out, "Output folder (created if missing)")->required();
  // The method's flags as the mapper has them, but for the loss flag's historical name.
  method::AddMethodFlags(app, opts->config, opts->method_flags);
  app.add_flag("--no-tags", opts->no_tags,
               "Skip the tag map (it takes minutes on datasets with thousands of tags)");
  app.add_option("--site-plan", opts->site_plan,
                 "the site's storage plan (layout.csv: kind,x0,y0,x1,y1; every kind but wall "
                 "holds goods) for the tag map: tags are taken to lie on or next to it; give "
                 "--start-pose unless the estimate's frame is the plan's")
      ->check(CLI::ExistingFile);
  app.add_option("--start-pose", opts->start_poses,
                 std::string(method::kStartPoseHelp) +
                     ": a prior in the solve, as in the mapper, so estimated.csv and the tag map "
                     "are in that frame");
  app.add_option("--start-sigma-m", opts->start.sigma_m, method::kStartSigmaMHelp)
      ->capture_default_str();
  app.add_option("--start-sigma-rad", opts->start.sigma_rad, method::kStartSigmaRadHelp)
      ->capture_default_str();
  app.add_option(
         "--closure-selection", opts->closure_selection,
         fmt::format("Which loop closures the solve keeps: none (every one, the robust "
                     "loss only down-weights), guard (drop those above the chi2 bound "
                     "after the solve, re-solve), gnc (graduated non-convexity with a "
                     "truncated least-squares loss), pcm (the largest set of pairwise-consistent "
                     "closures, then the guard), sequential (the guard batch by batch in the "
                     "order the closures arrived); default {} (docs/method.md)",
                     method::ClosureSelectionName(opts->config.closure_selection)))
      ->check(CLI::IsMember(method::ClosureSelectionNames()));
  app.add_flag("--no-closure-guard", opts->no_closure_guard,
               "Same as --closure-selection none: keep every loop closure, also those "
               "inconsistent with their calibrated covariance (the paper's method has no such "
               "check)");
  app.add_option("--inject-outliers", opts->injection.fraction,
                 "Measurement: add this many wrong loop closures, as a fraction of the accepted "
                 "ones, before the solve (needs ground truth); metrics.json's \"outliers\" says "
                 "how many were made and rejected")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--outlier-kind", opts->outlier_kind,
                 "Kind of the injected closures: flip (same place, heading wrong by pi), alias "
                 "(the neighbouring aisle, 3-6 m to the side), group (a stretch of a pass mapped "
                 "onto the neighbouring aisle, closures that agree with each other), mixed (a "
                 "third each)")
      ->check(CLI::IsMember(method::OutlierKindNames()));
  app.add_option("--outlier-seed", opts->injection.seed, "Seed of the injected closures")
      ->capture_default_str();
  app.add_flag("--quiet", opts->quiet, "No progress on stderr");
  app.add_option("--write-graph", opts->write_graph,
                 "Also write the solved RFID pose graph here as a g2o file (VERTEX_SE2 at the "
                 "solution, EDGE_SE2 odometry and loop closures with their information; vertex "
                 "ids by robot, then node order), e.g. for g2o_viewer or another optimiser");
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
