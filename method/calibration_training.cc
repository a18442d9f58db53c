#include "method/calibration_training.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "io/antennas_csv.h"
#include "method/dataset_runs.h"
#include "slam/pipeline/calibration_trainer.h"
#include "slam/similarity/antenna_mirror.h"

namespace tagfleet::method {

std::vector<ModelSpec> PaperModelSpecs() {
  std::vector<ModelSpec> specs;
  for (slam::SimilarityMeasure m : slam::kAllSimilarityMeasures)
    for (double d : {1.0, 2.0, 3.0}) specs.push_back({m, d});
  return specs;
}

namespace {

// The groups' pairs, pooled: each group is one frame, so no pair spans two.
StatusOr<slam::TrainingResult> AccumulateGroups(
    const std::vector<std::vector<slam::TrainingRun>>& groups, const io::Dataset& training,
    const slam::TrainingOptions& t) {
  slam::TrainingResult total;
  total.accumulator = slam::CalibrationAccumulator(t.bin_width);
  total.mirrored_accumulator = slam::CalibrationAccumulator(t.bin_width);
  for (const auto& group : groups) {
    if (group.empty()) continue;
    TAGFLEET_ASSIGN_OR_RETURN(slam::TrainingResult r, slam::AccumulateCalibrationPairs(
                                                          group, training.antenna_names.size(), t));
    total.accumulator.Merge(r.accumulator);
    total.mirrored_accumulator.Merge(r.mirrored_accumulator);
    total.num_mirrored_pairs += r.num_mirrored_pairs;
    total.num_fingerprints += r.num_fingerprints;
    total.num_pairs += r.num_pairs;
  }
  return total;
}

}  // namespace

StatusOr<io::CalibrationSet> CalibrateDataset(const io::Dataset& training,
                                              const std::vector<ModelSpec>& specs,
                                              const CalibrateOptions& options,
                                              const CalibrateProgress& progress) {
  if (training.antenna_names.empty())
    return InvalidArgumentError("the training dataset names no antenna");
  TAGFLEET_ASSIGN_OR_RETURN(TrainingRuns runs, TrainingRunsFromDataset(training));
  return CalibrateRuns(training, {std::move(runs.runs)}, specs, options, progress);
}

StatusOr<io::CalibrationSet> CalibrateRuns(
    const io::Dataset& training, const std::vector<std::vector<slam::TrainingRun>>& groups,
    const std::vector<ModelSpec>& specs, const CalibrateOptions& options,
    const CalibrateProgress& progress) {
  if (specs.empty()) return InvalidArgumentError("no model to calibrate");
  if (!(options.exclusion_m >= 0.0)) return InvalidArgumentError("exclusion must be >= 0");
  if (options.threads < 1) return InvalidArgumentError("threads must be >= 1");
  if (training.antenna_names.empty())
    return InvalidArgumentError("the training dataset names no antenna");
  std::vector<slam::TrainingRun> all_runs;
  for (const auto& group : groups) all_runs.insert(all_runs.end(), group.begin(), group.end());
  if (all_runs.empty()) return InvalidArgumentError("no training run");
  for (const ModelSpec& spec : specs) {
    slam::CombinedFingerprintOptions combine;
    combine.window_distance_m = spec.theta_d_m;
    combine.min_inquiries_per_m = options.min_inquiries_per_m;
    TAGFLEET_RETURN_IF_ERROR(combine.Validate());
  }

  io::CalibrationSet set;
  set.training_dataset = options.training_dataset;
  set.min_inquiries_per_m = options.min_inquiries_per_m;
  set.motion_noise = slam::EstimateMotionNoise(all_runs, slam::MotionNoiseModel{});
  set.motion_noise.relaxation = slam::MotionNoiseModel{}.relaxation;
  set.antennas = training.antenna_names;
  // Opposite-direction pairs are calibrated when the dataset declares its antennas' mirror.
  slam::AntennaMirror mirror;
  if (!training.antenna_mounts.empty()) {
    TAGFLEET_ASSIGN_OR_RETURN(set.mirror_partner,
                              io::MirrorPartners(training.antenna_mounts, training.antenna_names));
    TAGFLEET_ASSIGN_OR_RETURN(mirror, slam::AntennaMirror::Create(set.mirror_partner));
  }

  std::vector<std::optional<StatusOr<io::CalibrationModel>>> results(specs.size());
  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0;
  auto worker = [&]() {
    for (size_t i = next++; i < specs.size(); i = next++) {
      const auto start = std::chrono::steady_clock::now();
      slam::TrainingOptions t;
      t.measure = specs[i].measure;
      t.combine.window_distance_m = specs[i].theta_d_m;
      t.combine.min_inquiries_per_m = options.min_inquiries_per_m;
      t.exclusion_m = options.exclusion_m;
      t.bin_width = options.fit.bin_width;
      t.mirror = mirror;
      StatusOr<slam::TrainingResult> trained = AccumulateGroups(groups, training, t);
      std::optional<StatusOr<io::CalibrationModel>> result;
      if (!trained.ok()) {
        result.emplace(trained.status());
      } else {
        io::CalibrationModel m;
        m.measure = specs[i].measure;
        m.theta_d_m = specs[i].theta_d_m;
        m.bin_width = options.fit.bin_width;
        m.min_pairs_per_bin = options.fit.min_pairs_per_bin;
        m.num_fingerprints = trained->num_fingerprints;
        m.num_pairs = trained->num_pairs;
        m.exclusion_m = options.exclusion_m;
        m.calibration = slam::SimilarityCalibration::Fit(trained->accumulator, options.fit);
        if (!mirror.empty())
          m.mirrored = slam::SimilarityCalibration::Fit(trained->mirrored_accumulator, options.fit,
                                                        /*mirrored=*/true);
        result.emplace(std::move(m));
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(mu);
      results[i] = std::move(result);
      ++done;
      if (progress) progress({i, done, specs.size(), seconds});
    }
  };
  const int n = std::min<int>(options.threads, static_cast<int>(specs.size()));
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  for (size_t i = 0; i < specs.size(); ++i) {
    if (!results[i]->ok())
      return results[i]->status().WithContext(fmt::format(
          "{} at theta_D {} m", slam::SimilarityMeasureName(specs[i].measure), specs[i].theta_d_m));
    set.models.push_back(std::move(*results[i]).value());
  }
  return set;
}

namespace {

// The spread a constraint of bin `b` carries: about zero (same direction) or about the mean
// offset (mirrored), as (sigma_dist_m, sigma_angle_rad).
std::pair<double, double> ConstraintSigmas(const slam::SimilarityCalibration& calibration,
                                           const slam::CalibrationBin& b) {
  double sd = b.sigma_distance_m();
  if (calibration.mirrored() && b.pooled_count > 0)
    sd = std::sqrt(std::max(0.0, sd * sd - b.mean.x() * b.mean.x() - b.mean.y() * b.mean.y()));
  return {sd, b.sigma_angle_rad()};
}

nlohmann::json BinsJson(const slam::SimilarityCalibration& calibration) {
  nlohmann::json bins = nlohmann::json::array();
  for (const slam::CalibrationBin& b : calibration.bins()) {
    nlohmann::json j = {{"lo", b.lo},         {"hi", b.hi},
                        {"pairs", b.count},   {"usable", b.usable},
                        {"merged", b.merged}, {"heading_agrees", b.heading_agrees}};
    if (b.pooled_count > 0) {
      const auto [sd, sa] = ConstraintSigmas(calibration, b);
      j["sigma_dist_m"] = sd;
      j["sigma_angle_rad"] = sa;
      j["mean_dx_m"] = b.mean.x();
    }
    if (b.merged)
      j["pooled"] = {{"lo", b.pooled_lo}, {"hi", b.pooled_hi}, {"pairs", b.pooled_count}};
    bins.push_back(std::move(j));
  }
  return bins;
}

std::string BinTable(const slam::SimilarityCalibration& calibration) {
  std::string out;
  out += "  bin          pairs   sigma_dist_m  sigma_angle_rad  heading_ok  mean_dx_m  status\n";
  for (const slam::CalibrationBin& b : calibration.bins()) {
    std::string status = "own";
    if (!b.usable)
      status = "unusable (too few pairs even pooled)";
    else if (b.merged)
      status = fmt::format("merged: pairs of [{:.1f}, {:.1f}), {} in all", b.pooled_lo, b.pooled_hi,
                           b.pooled_count);
    const bool has_moment = b.pooled_count > 0;
    const auto [sd, sa] = ConstraintSigmas(calibration, b);
    const std::string ok =
        b.count > 0 ? fmt::format("{:.1f}%", 100.0 * static_cast<double>(b.heading_agrees) /
                                                 static_cast<double>(b.count))
                    : "-";
    out += fmt::format("  [{:.1f}, {:.1f})  {:>9}  {:>12}  {:>15}  {:>10}  {:>9}  {}\n", b.lo, b.hi,
                       b.count, has_moment ? fmt::format("{:.3f}", sd) : "-",
                       has_moment ? fmt::format("{:.3f}", sa) : "-", ok,
                       has_moment ? fmt::format("{:.2f}", b.mean.x()) : "-", status);
  }
  return out;
}

}  // namespace

std::string FormatModelTable(const io::CalibrationModel& model) {
  std::string out = fmt::format(
      "{} at theta_D = {} m: {} fingerprints, {} pairs (exclusion {} m, bins of {}, at least {} "
      "pairs per bin)\n",
      slam::SimilarityMeasureName(model.measure), model.theta_d_m, model.num_fingerprints,
      model.num_pairs, model.exclusion_m, model.bin_width, model.min_pairs_per_bin);
  out += BinTable(model.calibration);
  if (model.mirrored) {
    out += "  mirrored pairs (opposite passes, constraint heading pi at the mean offset):\n";
    out += BinTable(*model.mirrored);
  }
  return out;
}

nlohmann::json ModelJson(const io::CalibrationModel& model) {
  nlohmann::json j = {{"measure", slam::SimilarityMeasureName(model.measure)},
                      {"theta_d_m", model.theta_d_m},
                      {"fingerprints", model.num_fingerprints},
                      {"pairs", model.num_pairs},
                      {"exclusion_m", model.exclusion_m},
                      {"bin_width", model.bin_width},
                      {"min_pairs_per_bin", model.min_pairs_per_bin},
                      {"bins", BinsJson(model.calibration)}};
  if (model.mirrored) j["mirrored_bins"] = BinsJson(*model.mirrored);
  return j;
}

}  // namespace tagfleet::method
