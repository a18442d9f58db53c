// `tagfleet map-tags`: the second mapping pass along a given trajectory.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "io/calibration_file.h"
#include "io/dataset.h"
#include "io/number_format.h"
#include "io/pose_csv.h"
#include "io/tag_change_log_csv.h"
#include "io/tag_map_csv.h"
#include "method/change_evaluation.h"
#include "method/evaluation_output.h"
#include "method/progress_bar.h"
#include "method/site_plan_reader.h"
#include "method/start_priors.h"
#include "method/tag_mapping.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct MapTagsOptions {
  std::string dataset;
  std::string calibration;
  std::string estimated;
  bool ground_truth = false;
  std::string out;
  bool json = false;
  std::string training;  // Learn the detection model from this dataset instead.
  bool binomial = false;
  int gain_classes = slam::DetectionModelOptions{}.gain_classes;
  slam::TagMapOptions map;
  std::string summary = "median";
  std::string site_plan;
  std::vector<std::string> start_poses;
  std::string loop_closures;      // Kept closures: the trajectory's uncertainty from them.
  double outlier_rate = -1.0;     // < 0: the model's.
  bool fit_outlier_rate = false;  // With --training.
  double round_s = 0.0;           // > 0: replay in fleet-time rounds (method::BuildTagMap).
  std::string changes_out;        // With --round: the detected changes.
};

int RunMapTags(const MapTagsOptions& o) {
  auto dataset = io::ReadDataset(o.dataset);
  if (!dataset.ok()) {
    std::fprintf(stderr, "map-tags: %s\n", dataset.status().message().c_str());
    return 1;
  }
  auto calib = io::ReadCalibrationFile(o.calibration);
  if (!calib.ok()) {
    std::fprintf(stderr, "map-tags: %s\n", calib.status().message().c_str());
    return 1;
  }
  if (!o.training.empty()) {
    auto training = io::ReadDataset(o.training);
    if (!training.ok()) {
      std::fprintf(stderr, "map-tags: %s\n", training.status().message().c_str());
      return 1;
    }
    slam::DetectionModelOptions dm;
    dm.fit_overdispersion = !o.binomial;
    dm.gain_classes = o.gain_classes;
    dm.fit_outlier_rate = o.fit_outlier_rate;
    method::CovarianceScaleFit scale_fit;
    Status scale_status;
    auto model = method::TrainDetectionModelAndScale(*training, dm, &scale_fit, &scale_status);
    if (!model.ok()) {
      std::fprintf(stderr, "map-tags: %s\n", model.status().message().c_str());
      return 1;
    }
    calib->detection_model = std::move(model).value();
    std::fprintf(stderr,
                 "detection model from %s: concentration %g, path prior %.3f m, outlier rate %g, "
                 "reach %.2f m\n",
                 o.training.c_str(), calib->detection_model.concentration(),
                 calib->detection_model.path_prior_m(), calib->detection_model.outlier_rate(),
                 calib->detection_model.ReachM());
    if (scale_status.ok())
      std::fprintf(stderr, "%s\n", method::DescribeCovarianceScaleFit(scale_fit).c_str());
    else
      std::fprintf(stderr, "map-tags: note: no covariance scale derived from %s (%s)\n",
                   o.training.c_str(), scale_status.message().c_str());
  }
  if (o.outlier_rate >= 0.0) calib->detection_model.SetOutlierRate(o.outlier_rate);
  if (calib->detection_model.empty()) {
    std::fprintf(stderr,
                 "map-tags: %s holds no detection model (calibrate on a dataset with tags.csv)\n",
                 o.calibration.c_str());
    return 1;
  }
  std::map<std::string, slam::Trajectory> trajectories;
  if (o.ground_truth) {
    if (!dataset->has_ground_truth()) {
      std::fprintf(stderr, "map-tags: %s has no ground_truth.csv\n", o.dataset.c_str());
      return 1;
    }
    for (const auto& r : dataset->Robots()) trajectories[r] = dataset->GroundTruthOf(r);
  } else {
    auto poses = io::ReadPoseCsvFile(o.estimated);
    if (!poses.ok()) {
      std::fprintf(stderr, "map-tags: %s\n", poses.status().message().c_str());
      return 1;
    }
    for (const auto& p : *poses) {
      auto& t = trajectories[p.robot];
      t.stamps_s.push_back(p.stamp_s);
      t.poses.push_back(p.pose);
    }
  }
  slam::TagMapOptions map = o.map;
  if (!o.start_poses.empty()) {
    // How many start poses there were and the distance the fit left, or why it failed.
    auto move = [&]() -> StatusOr<std::pair<size_t, double>> {
      method::StartPriors priors;
      TAGFLEET_ASSIGN_OR_RETURN(priors.poses, method::ParseStartPoses(o.start_poses));
      TAGFLEET_RETURN_IF_ERROR(priors.Validate());
      TAGFLEET_RETURN_IF_ERROR(method::CheckStartPoseRobots(priors.poses, dataset->Robots()));
      std::map<std::string, slam::Trajectory> odometry;
      for (const io::StartPose& s : priors.poses) odometry[s.robot] = dataset->OdometryOf(s.robot);
      TAGFLEET_ASSIGN_OR_RETURN(double left,
                                method::MoveToStartPoses(priors.poses, odometry, trajectories));
      return std::make_pair(priors.poses.size(), left);
    };
    StatusOr<std::pair<size_t, double>> moved = move();
    if (!moved.ok()) {
      std::fprintf(stderr, "map-tags: --start-pose: %s\n", moved.status().message().c_str());
      return 2;
    }
    if (moved->first > 1)
      std::fprintf(stderr,
                   "start poses: the estimate moved onto %zu of them, largest distance left "
                   "%.3f m\n",
                   moved->first, moved->second);
  }
  if (!o.site_plan.empty()) {
    StatusOr<slam::SitePlan> plan = method::ReadSitePlan(o.site_plan);
    if (!plan.ok()) {
      std::fprintf(stderr, "map-tags: --site-plan: %s\n", plan.status().message().c_str());
      return 1;
    }
    std::fprintf(stderr, "site plan %s: %zu storage areas\n", o.site_plan.c_str(), plan->size());
    map.posterior.site_plan = std::make_shared<const slam::SitePlan>(std::move(plan).value());
  }
  std::fprintf(stderr, "mapping %zu tags along %zu robot trajectories...\n", dataset->tags.size(),
               trajectories.size());
  map.posterior.summary = o.summary == "grid"     ? slam::TagSummary::kWholeGrid
                          : o.summary == "peak"   ? slam::TagSummary::kPeak
                          : o.summary == "median" ? slam::TagSummary::kMedian
                                                  : slam::TagSummary::kMainMode;
  std::optional<method::TrajectoryUncertainty> uncertainty;
  if (!o.loop_closures.empty()) {
    auto ends = method::ReadKeptClosureEnds(o.loop_closures);
    if (!ends.ok()) {
      std::fprintf(stderr, "map-tags: --loop-closures: %s\n", ends.status().message().c_str());
      return 1;
    }
    uncertainty.emplace();
    uncertainty->anchors = std::move(ends).value();
    uncertainty->noise = method::ChainNoiseOf(calib->motion_noise);
    std::fprintf(stderr, "trajectory uncertainty between %zu kept loop closures\n",
                 uncertainty->anchors.size() / 2);
  }
  std::fprintf(stderr, "covariance scale %s\n",
               method::DescribeCovarianceScale(map.posterior, calib->detection_model).c_str());
  method::ProgressBar bar(stderr, "tags");
  map.changes.enabled = o.round_s > 0.0;
  if (o.round_s > 0.0) map.max_visits = slam::kLifelongMaxVisits;
  auto built = method::BuildTagMap(
      *dataset, trajectories, calib->detection_model, map,
      [&](size_t done, size_t total) { bar.Update(done, total); },
      uncertainty ? &*uncertainty : nullptr, o.round_s);
  bar.Finish();
  if (!built.ok()) {
    std::fprintf(stderr, "map-tags: %s\n", built.status().message().c_str());
    return 1;
  }
  std::optional<method::ChangeEvaluation> change_evaluation;
  const std::vector<io::TagMapRow> rows = method::TagRows(*built, dataset->tags, dataset->Robots());
  if (o.round_s > 0.0) {
    const std::vector<io::TagChangeLogRow> changes = method::TagChangeRows(*built, dataset->tags);
    const std::string path =
        o.changes_out.empty()
            ? (std::filesystem::path(o.out).parent_path() / method::kTagChangesEstimatedFile)
                  .string()
            : o.changes_out;
    if (const Status s = io::WriteTagChangeLogCsv(path, changes); !s.ok()) {
      std::fprintf(stderr, "map-tags: %s\n", s.message().c_str());
      return 1;
    }
    std::fprintf(stderr, "%s, written to %s\n", method::CountTagChanges(changes).c_str(),
                 path.c_str());
    if (!dataset->tag_changes.empty() && dataset->has_ground_truth()) {
      std::vector<slam::Epc> estimated;
      for (const io::TagMapRow& r : rows) estimated.push_back(r.epc);
      const std::optional<slam::Pose2> joint =
          o.ground_truth ? std::nullopt : method::JointAlignment(*dataset, trajectories);
      change_evaluation = method::EvaluateChanges(
          *dataset, changes, estimated, calib->detection_model, joint.value_or(slam::Pose2()));
    }
  }
  if (const Status s = io::WriteTagMapCsv(o.out, rows); !s.ok()) {
    std::fprintf(stderr, "map-tags: %s\n", s.message().c_str());
    return 1;
  }
  const std::optional<slam::Pose2> joint =
      o.ground_truth ? std::nullopt : method::JointAlignment(*dataset, trajectories);
  const bool aligned = joint.has_value();
  const slam::Pose2 align = joint.value_or(slam::Pose2());
  const method::TagErrorMetrics m = method::EvaluateTags(rows, *dataset, align);
  if (o.json) {
    // The same keys as the "tags" object of evaluate's metrics.json.
    nlohmann::json j = method::TagErrorJson(m, aligned);
    if (change_evaluation) j["changes"] = method::ChangeEvaluationJson(*change_evaluation);
    PrintJson(j);
  } else {
    std::printf("tags estimated %zu (of %zu in tags.csv), written to %s\n", m.num_estimated,
                m.num_true_tags, o.out.c_str());
    if (m.num_compared > 0) {
      std::printf(
          "tag error: mean %.3f m, median %.3f m, p90 %.3f m, max %.3f m; inside 95%% ellipse "
          "%.1f%%; multimodal %zu; unplaced %zu; mean 95%% radius %.3f m (%.2f x mean error)\n",
          m.mean_m, m.median_m, m.p90_m, m.max_m, 100.0 * m.inside_95, m.multimodal, m.unplaced,
          m.mean_radius95_m, m.radius_to_error);
    }
    if (change_evaluation)
      std::printf("%s", method::FormatChangeEvaluation(*change_evaluation).c_str());
  }
  return 0;
}

const CommandRegistration kRegistration("map-tags", [](CLI::App& app) {
  app.description(
      "Estimate every tag's position (mean, covariance) along a trajectory: the second mapping "
      "pass. Writes epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state and, with "
      "tags.csv, reports the tag error after aligning the trajectory to ground truth.");
  auto o = std::make_shared<MapTagsOptions>();
  app.add_option("--dataset", o->dataset, "dataset folder")->required();
  app.add_option("--calibration", o->calibration, "calibration file with a detection model")
      ->required();
  auto* est = app.add_option("--estimated", o->estimated,
                             "trajectory to map along (odometry.csv columns, e.g. estimated.csv)");
  auto* gt = app.add_flag("--ground-truth", o->ground_truth,
                          "map along the dataset's ground truth (an upper bound on accuracy)");
  est->excludes(gt);
  app.add_option("--out", o->out, "output CSV")->required();
  app.add_flag("--json", o->json, "print the metrics as one JSON object");
  app.add_option("--training", o->training,
                 "learn the detection model from this dataset (ground truth and tags.csv) instead "
                 "of the calibration file's");
  app.add_flag("--binomial", o->binomial, "with --training: plain Binomial counts");
  app.add_option("--gain-classes", o->gain_classes, "with --training: tag gain classes")
      ->capture_default_str();
  app.add_option("--temperature", o->map.posterior.temperature,
                 "divide every log-likelihood by this")
      ->capture_default_str();
  app.add_option("--correlation", o->map.correlation_m,
                 "weight each inquiry by 1 / (inquiries within this radius); 0 = weight 1")
      ->capture_default_str();
  app.add_option("--path-prior", o->map.posterior.path_prior_m,
                 "prior: a tag lies at most this far from the nearest inquiry pose, m (0 = none; "
                 "negative = the detection model's, learned in training)")
      ->capture_default_str();
  app.add_option("--path-prior-sigma", o->map.posterior.path_prior_sigma_m,
                 "fall-off of the path prior beyond --path-prior, m")
      ->capture_default_str();
  app.add_option("--path-prior-floor", o->map.posterior.path_prior_floor,
                 "the path prior's lowest value, as a share of its flat part (0 = Gaussian "
                 "fall-off only; default 0.2, or 0.5 with --site-plan)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--site-plan", o->site_plan,
                 "the site's storage plan (layout.csv: kind,x0,y0,x1,y1; every kind but wall "
                 "holds goods) in the trajectories' frame: tags are taken to lie on or next to "
                 "it (see --start-pose)")
      ->check(CLI::ExistingFile);
  app.add_option("--site-plan-margin", o->map.posterior.site_plan_margin_m,
                 "with --site-plan: how far off a storage area a tag may still lie, m")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--site-plan-sigma", o->map.posterior.site_plan_sigma_m,
                 "with --site-plan: the prior's fall-off beyond the margin, m")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  app.add_option("--site-plan-floor", o->map.posterior.site_plan_floor,
                 "with --site-plan: the prior's lowest value, as a share of its value on the plan")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* start = app.add_option(
      "--start-pose", o->start_poses,
      std::string(method::kStartPoseHelp) +
          ": the --estimated trajectories are moved rigidly onto them (with several, the "
          "least-squares fit); an estimate made with the same start poses stays where it is");
  start->excludes(gt);
  app.add_option("--loop-closures", o->loop_closures,
                 "loop_closures.csv of the --estimated solve: the trajectory's uncertainty "
                 "between its kept closures (odometry noise of the calibration) goes into every "
                 "tag's covariance")
      ->check(CLI::ExistingFile)
      ->excludes(gt);
  app.add_option("--outlier-rate", o->outlier_rate,
                 "share of detections from anywhere within reach (reflections); default: the "
                 "detection model's, learned in training; 0 = none")
      ->check(CLI::Range(0.0, 0.5));
  app.add_flag("--fit-outlier-rate", o->fit_outlier_rate,
               "with --training: fit the outlier rate to the training detections (else 0)");
  app.add_option("--unplaced-places", o->map.posterior.unplaced_min_places,
                 "a tag detected from fewer independent places is unplaced")
      ->capture_default_str();
  app.add_option("--unplaced-radius", o->map.posterior.unplaced_radius_m,
                 "a tag whose 95% radius exceeds this is unplaced, m (negative: the detection "
                 "model's reach; 0 = never)")
      ->capture_default_str();
  app.add_option("--covariance-scale", o->map.posterior.covariance_scale,
                 "multiply a unimodal posterior's second moment by this (1 = raw); default: the "
                 "detection model's, derived from its training drive's tags (" +
                     io::FormatDouble(slam::kDefaultCovarianceScale) + " if it has none)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--round", o->round_s,
                 "replay the inquiries in fleet-time order with a round of the tag map every "
                 "this many seconds, as the running mapper does, and detect moved, missing and "
                 "appeared tags (0 = every inquiry at once, no change detection)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  app.add_option("--changes-out", o->changes_out,
                 std::string("with --round: where to write the detected changes (default: ") +
                     method::kTagChangesEstimatedFile + " next to --out)");
  app.add_option("--summary", o->summary,
                 "the position: the posterior's spatial median (the least expected distance to "
                 "the tag), its mean over the grid or over the main mode, or its peak; the "
                 "covariance is the second moment about it")
      ->check(CLI::IsMember({"mode", "grid", "peak", "median"}))
      ->capture_default_str();
  return [o]() -> int {
    if (o->estimated.empty() && !o->ground_truth) {
      std::fprintf(stderr, "map-tags: give --estimated FILE or --ground-truth\n");
      return 2;
    }
    return RunMapTags(*o);
  };
});

}  // namespace
}  // namespace tagfleet::tools
