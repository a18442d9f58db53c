// `tagfleet calibrate`: learns the loop-closure uncertainty models of Sect. IV-D from a training
// dataset and writes them, with the odometry noise, to one calibration file. With ground truth
// the pairs are labelled by it; without (or with --self-calibrate) by the method's own estimate,
// iterated until the models stop changing (method/self_calibration.h).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/calibration_file.h"
#include "io/dataset.h"
#include "io/text_file.h"
#include "method/calibration_figure.h"
#include "method/calibration_training.h"
#include "method/method_config.h"
#include "method/method_config_schema.h"
#include "method/self_calibration.h"
#include "method/tag_mapping.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct CalibrateCommandOptions {
  std::string dataset;
  std::string tag_training;  // Empty: the detection model is learned from `dataset`.
  std::string out;
  std::string measure;            // Empty: all three.
  std::optional<double> theta_d;  // Unset: 1, 2 and 3 m.
  std::string figure;             // Empty: beside the calibration file.
  double exclusion_m = method::RecommendedConfig().exclusion_m;
  double bin_width = 0.1;
  int64_t min_pairs = slam::CalibrationOptions{}.min_pairs_per_bin;
  double min_inquiries_per_m = 3.0;
  int threads = 2;
  bool self_calibrate = false;  // Even if the dataset has ground truth.
  int max_rounds = method::SelfCalibrateOptions{}.max_rounds;
  double tolerance = method::SelfCalibrateOptions{}.tolerance;
  bool write_unconverged = false;
  bool no_holdout = false;
  double holdout_block_m = method::SelfCalibrateOptions{}.holdout_block_m;
  std::string motion_noise_from;  // Empty: the default odometry noise.
  bool json = false;
};

std::vector<method::ModelSpec> SpecsFor(const CalibrateCommandOptions& o) {
  std::vector<method::ModelSpec> specs;
  for (const method::ModelSpec& s : method::PaperModelSpecs()) {
    if (!o.measure.empty() && slam::SimilarityMeasureName(s.measure) != o.measure) continue;
    if (o.theta_d && std::abs(s.theta_d_m - *o.theta_d) > 1e-9) continue;
    specs.push_back(s);
  }
  // A --theta-d outside the paper's grid.
  if (specs.empty() && o.theta_d) {
    for (slam::SimilarityMeasure m : slam::kAllSimilarityMeasures)
      if (o.measure.empty() || slam::SimilarityMeasureName(m) == o.measure)
        specs.push_back({m, *o.theta_d});
  }
  return specs;
}

// Fig. 1 is drawn for S_seq at 3 m when that model was calibrated, else for the first model.
const io::CalibrationModel& FigureModel(const io::CalibrationSet& set) {
  const io::CalibrationModel* m = set.Find(slam::SimilarityMeasure::kSeq, 3.0);
  return m ? *m : set.models.front();
}

// Self-calibration with one progress line per round on stderr. Prints its own errors; a run that
// does not converge is an error unless --write-unconverged.
StatusOr<io::CalibrationSet> SelfCalibrate(const CalibrateCommandOptions& o,
                                           const io::Dataset& dataset,
                                           const std::vector<method::ModelSpec>& specs,
                                           const method::CalibrateOptions& calibrate) {
  method::SelfCalibrateOptions options;
  options.calibrate = calibrate;
  options.max_rounds = o.max_rounds;
  options.tolerance = o.tolerance;
  options.holdout = !o.no_holdout;
  options.holdout_block_m = o.holdout_block_m;
  if (!o.motion_noise_from.empty()) {
    StatusOr<io::CalibrationSet> from = io::ReadCalibrationFile(o.motion_noise_from);
    if (!from.ok()) {
      fmt::print(stderr, "calibrate: --motion-noise-from: {}\n", from.status().message());
      return from.status();
    }
    options.motion_noise = from->motion_noise;
  }
  fmt::print(stderr,
             "self-calibrating {} model(s){}: pairs labelled by the method's own estimate{}, at "
             "most {} round(s) after the odometry round, tolerance {:.1f}%\n",
             specs.size(), dataset.has_ground_truth() ? " (ground truth present, not used)" : "",
             options.holdout ? " (hold-out solves)" : "", options.max_rounds,
             100.0 * options.tolerance);
  StatusOr<method::SelfCalibrationResult> r = method::SelfCalibrateDataset(
      dataset, specs, options, [](const method::SelfCalibrationRound& round) {
        std::string sigmas;
        for (double s : round.sigma_m) sigmas += std::isnan(s) ? " -" : fmt::format(" {:.3f}", s);
        std::string line =
            round.round == 0
                ? fmt::format("  round 0 (odometry labels, each robot alone): {} pairs",
                              round.pairs)
                : fmt::format(
                      "  round {}: change {:.1f}% ({}); {} closures, {} dropped, {} "
                      "frame(s); {} pairs",
                      round.round, 100.0 * round.change.value_or(0.0), round.change_at,
                      round.closures, round.dropped, round.frames, round.pairs);
        if (round.truth_error_m)
          line += fmt::format("; estimate vs ground truth {:.3f} m", *round.truth_error_m);
        fmt::print(stderr, "{}; sigma_dist per bin:{} ({:.1f} s)\n", line, sigmas, round.seconds);
      });
  if (!r.ok()) {
    fmt::print(stderr, "calibrate: {}: {}\n", o.dataset, r.status().message());
    return r.status();
  }
  if (!r->converged) {
    const std::string message = method::NotConvergedMessage(*r, options);
    if (!o.write_unconverged) {
      fmt::print(stderr,
                 "calibrate: {}: {}; nothing written (raise --max-rounds or --tolerance, or "
                 "pass --write-unconverged)\n",
                 o.dataset, message);
      return FailedPreconditionError(message);
    }
    fmt::print(stderr, "calibrate: warning: {}; writing it anyway (--write-unconverged)\n",
               message);
  }
  return std::move(r->calibration);
}

int Run(const CalibrateCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<method::ModelSpec> specs = SpecsFor(o);
  fmt::print(stderr, "reading training dataset {}\n", o.dataset);
  StatusOr<io::Dataset> dataset = io::ReadDataset(o.dataset);
  if (!dataset.ok()) {
    fmt::print(stderr, "calibrate: {}\n", dataset.status().message());
    return 1;
  }
  // Read before the long calibration, so that a bad tag training set fails at once.
  std::optional<io::Dataset> tag_dataset;
  if (!o.tag_training.empty()) {
    fmt::print(stderr, "reading tag training dataset {}\n", o.tag_training);
    StatusOr<io::Dataset> d = io::ReadDataset(o.tag_training);
    if (!d.ok()) {
      fmt::print(stderr, "calibrate: --tag-training: {}\n", d.status().message());
      return 1;
    }
    if (d->tag_truth.empty()) {
      fmt::print(stderr,
                 "calibrate: --tag-training {}: no tags.csv, which the detection model needs\n",
                 o.tag_training);
      return 1;
    }
    tag_dataset = std::move(d).value();
  }
  method::CalibrateOptions options;
  options.exclusion_m = o.exclusion_m;
  options.min_inquiries_per_m = o.min_inquiries_per_m;
  options.fit.bin_width = o.bin_width;
  options.fit.min_pairs_per_bin = o.min_pairs;
  options.threads = o.threads;
  options.training_dataset = o.dataset;
  const bool self = o.self_calibrate || !dataset->has_ground_truth();
  StatusOr<io::CalibrationSet> set = io::CalibrationSet{};
  if (self) {
    StatusOr<io::CalibrationSet> s = SelfCalibrate(o, *dataset, specs, options);
    if (!s.ok()) return 1;
    set = std::move(s).value();
  } else {
    fmt::print(stderr, "calibrating {} model(s) on {} thread(s)...\n", specs.size(), o.threads);
    set = method::CalibrateDataset(*dataset, specs, options, [&](const method::ModelDone& d) {
      fmt::print(stderr, "  [{}/{}] {} at theta_D {} m done in {:.1f} s\n", d.done, d.total,
                 slam::SimilarityMeasureName(specs[d.index].measure), specs[d.index].theta_d_m,
                 d.seconds);
    });
  }
  if (!set.ok()) {
    fmt::print(stderr, "calibrate: {}: {}\n", o.dataset, set.status().message());
    return 1;
  }
  // The second mapping pass (tag positions) reads its sensor model from the same file. It may
  // come from a drive of its own at the site (the tags' distances from the path and the antenna
  // offsets a corridor never shows), while the loop-closure models keep the training set's.
  // The detection model is fitted against true poses: without --tag-training a self-calibrated
  // file holds none (and a forced self-calibration does not take it from the ground truth).
  const io::Dataset& tags_from = tag_dataset ? *tag_dataset : *dataset;
  const std::string& tags_from_dir = tag_dataset ? o.tag_training : o.dataset;
  if (self && !tag_dataset) {
    fmt::print(stderr,
               "calibrate: note: self-calibrated, so the file holds no detection model for tag "
               "mapping (see --tag-training)\n");
  } else if (!tags_from.tag_truth.empty()) {
    fmt::print(stderr, "learning the RFID detection model for tag mapping from {}...\n",
               tags_from_dir);
    method::CovarianceScaleFit scale_fit;
    Status scale_status;
    StatusOr<slam::DetectionModel> detection =
        method::TrainDetectionModelAndScale(tags_from, {}, &scale_fit, &scale_status);
    if (!detection.ok()) {
      fmt::print(stderr, "calibrate: {}: {}\n", tags_from_dir, detection.status().message());
      return 1;
    }
    set->detection_model = std::move(detection).value();
    if (scale_status.ok())
      fmt::print(stderr, "{}\n", method::DescribeCovarianceScaleFit(scale_fit));
    else
      fmt::print(stderr, "calibrate: note: no covariance scale derived ({}); tag maps use {}\n",
                 scale_status.message(), method::DescribeCovarianceScale({}, set->detection_model));
    for (const std::string& robot : tags_from.Robots()) {
      const slam::Trajectory truth = tags_from.GroundTruthOf(robot);
      for (const slam::Inquiry* q : tags_from.InquiriesOf(robot))
        set->detection_model_inquiries += !truth.empty() && truth.Covers(q->stamp_s) ? 1 : 0;
    }
    if (!o.json)
      fmt::print(
          "detection model from {}: {} inquiries, path prior {:.3f} m, covariance scale {}\n",
          tags_from_dir, set->detection_model_inquiries, set->detection_model.path_prior_m(),
          method::DescribeCovarianceScale({}, set->detection_model));
  } else {
    fmt::print(stderr,
               "calibrate: note: {} has no tags.csv, so the file holds no detection model for "
               "tag mapping (see --tag-training)\n",
               o.dataset);
  }
  if (const Status w = io::WriteCalibrationFile(*set, o.out); !w.ok()) {
    fmt::print(stderr, "calibrate: {}\n", w.message());
    return 1;
  }
  const std::string figure =
      o.figure.empty() ? std::filesystem::path(o.out).replace_extension("").string() + "_fig1.svg"
                       : o.figure;
  if (const Status w =
          io::WriteTextFileAtomically(figure, method::RenderCalibrationFigure(FigureModel(*set)));
      !w.ok()) {
    fmt::print(stderr, "calibrate: {}\n", w.message());
    return 1;
  }

  const slam::MotionNoiseModel& mn = set->motion_noise;
  if (o.json) {
    nlohmann::json models = nlohmann::json::array();
    for (const io::CalibrationModel& m : set->models) models.push_back(method::ModelJson(m));
    nlohmann::json doc = {
        {"out", o.out},
        {"figure", figure},
        {"self_calibrated", self},
        {"motion_noise",
         {{"source", !self                         ? "training"
                     : o.motion_noise_from.empty() ? "default"
                                                   : "file"},
          {"forward_var_per_m", mn.forward_var_per_m},
          {"lateral_var_per_m", mn.lateral_var_per_m},
          {"heading_var_per_rad", mn.heading_var_per_rad},
          {"heading_var_per_m", mn.heading_var_per_m}}},
        {"models", std::move(models)},
        {"seconds",
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
    if (!set->detection_model.empty())
      doc["detection_model"] = {{"inquiries", set->detection_model_inquiries},
                                {"path_prior_m", set->detection_model.path_prior_m()},
                                {"covariance_scale", set->detection_model.covariance_scale()}};
    PrintJson(doc);
    return 0;
  }
  fmt::print(
      "odometry noise {}: forward {:.3g} m^2/m, lateral {:.3g} m^2/m, "
      "heading {:.3g} rad^2/rad and {:.3g} rad^2/m\n",
      !self                         ? "from the training runs"
      : o.motion_noise_from.empty() ? "(defaults: not observable without ground truth)"
                                    : "from " + o.motion_noise_from,
      mn.forward_var_per_m, mn.lateral_var_per_m, mn.heading_var_per_rad, mn.heading_var_per_m);
  for (const io::CalibrationModel& m : set->models) fmt::print("{}", method::FormatModelTable(m));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("wrote {} ({}) and {} in {:.1f} s\n", o.out, set->Describe(), figure, seconds);
  return 0;
}

const CommandRegistration kReg("calibrate", [](CLI::App& app) {
  app.description(
      "Calibrate the loop-closure models (Sect. IV-D): on a training dataset with ground truth, "
      "bin the similarity of all fingerprint pairs in steps of 0.1 and store per bin the spread "
      "of the true displacement, plus the odometry noise, in a versioned protobuf file. Without "
      "--measure/--theta-d every measure is calibrated for theta_D 1, 2 and 3 m. Also writes "
      "Fig. 1 (right) as an SVG. A dataset without ground_truth.csv (or --self-calibrate) is "
      "self-calibrated: pairs are labelled by odometry (round 0), then by the method's own "
      "optimised trajectory, round after round, until no usable bin's sigma changes by "
      "--tolerance or more; the odometry noise keeps its defaults or comes from "
      "--motion-noise-from.");
  auto opts = std::make_shared<CalibrateCommandOptions>();
  app.add_option("--dataset", opts->dataset,
                 "Training dataset folder (without ground_truth.csv it is self-calibrated)")
      ->required();
  app.add_option("--out", opts->out, "Calibration file to write")->required();
  app.add_flag("--json", opts->json,
               "Print the models (per bin sigma and pairs) as one JSON document on stdout");
  app.add_option("--tag-training", opts->tag_training,
                 "Learn the tag detection model from this dataset (ground truth and tags.csv, "
                 "e.g. a calibration drive at the site) instead of --dataset");
  app.add_option("--measure", opts->measure, "Only this measure: single|seq|term")
      ->check(method::MethodConfigField("measure").check);
  app.add_option("--theta-d", opts->theta_d, "Only this window distance theta_D in metres")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--figure", opts->figure,
                 "Fig. 1 SVG path (default: CALIB without extension + _fig1.svg)");
  app.add_option("--exclusion", opts->exclusion_m,
                 "Same-robot pairs closer than this along the path (m) are left out; keep it "
                 "equal to evaluate's")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--bin-width", opts->bin_width, "Similarity bin width")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--min-pairs", opts->min_pairs,
                 "Bins with fewer pairs pool their neighbours' pairs; unusable if still short")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--min-inquiries-per-m", opts->min_inquiries_per_m,
                 "Minimum combination density (paper: three per metre)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--threads", opts->threads, "Models calibrated in parallel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_flag("--self-calibrate", opts->self_calibrate,
               "Self-calibrate even though the dataset has ground truth (which then only scores "
               "each round's estimate on stderr)");
  app.add_option("--max-rounds", opts->max_rounds,
                 "Self-calibration: re-estimation rounds after the odometry round before giving "
                 "up")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--tolerance", opts->tolerance,
                 "Self-calibration: converged when no usable bin's sigma changed by this "
                 "fraction or more in a round")
      ->check(CLI::Range(1e-6, 10.0))
      ->capture_default_str();
  app.add_flag("--write-unconverged", opts->write_unconverged,
               "Self-calibration: write the last round's models even if they did not converge "
               "(the file records it); default: exit 1 and write nothing");
  app.add_flag("--no-holdout", opts->no_holdout,
               "Self-calibration: label pairs by the full solve instead of hold-out solves (the "
               "self-consistent scheme whose sigmas shrink; for comparison)");
  app.add_option("--holdout-block", opts->holdout_block_m,
                 "Self-calibration: path length (m) of the blocks that alternate between the two "
                 "hold-out folds")
      ->check(CLI::Range(0.5, 1e4))
      ->capture_default_str();
  app.add_option("--motion-noise-from", opts->motion_noise_from,
                 "Self-calibration: take the odometry noise from this calibration file (the same "
                 "robots calibrated against ground truth elsewhere) instead of the defaults");
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
