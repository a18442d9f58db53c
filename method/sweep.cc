#include "method/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "method/evaluation.h"
#include "method/method_config.h"
#include "method/threshold_graph.h"

namespace tagfleet::method {
namespace {

struct Job {
  size_t dataset = 0;
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  double theta_d_m = 0.0;
  std::optional<double> automatic;  // This model's automatic threshold, if asked for.
};

StatusOr<std::vector<SweepRow>> RunJob(const SweepDataset& data,
                                       const io::CalibrationSet& calibration, const SweepGrid& grid,
                                       const Job& job, const std::function<void()>& run_done) {
  MethodConfig config;
  config.measure = job.measure;
  config.theta_d_m = job.theta_d_m;
  std::vector<double> thresholds = grid.theta_s;
  if (job.automatic && std::none_of(thresholds.begin(), thresholds.end(),
                                    [&](double t) { return std::abs(t - *job.automatic) < 1e-9; }))
    thresholds.push_back(*job.automatic);
  std::sort(thresholds.begin(), thresholds.end());
  config.theta_s = thresholds.front();
  config.relaxation = grid.relaxation.front();
  config.exclusion_m = grid.exclusion_m;
  config.init = grid.init;
  config.max_iterations = grid.max_iterations;
  FeedCpuTimes cpu;
  TAGFLEET_ASSIGN_OR_RETURN(auto pipeline_or,
                            RunDetection(data.dataset, calibration, config, {}, &cpu));
  const slam::MappingPipeline& pipeline = *pipeline_or;
  const std::vector<slam::RobotTrajectory> odometry = OdometryTrajectories(pipeline);
  const auto& detection = pipeline.stats().detection_seconds;
  const double det_median_ms = 1e3 * Median(detection);
  const double det_p99_ms = 1e3 * Quantile(detection, 0.99);
  const double det_max_ms = 1e3 * Max(detection);
  const double cpu_median_ms = 1e3 * Median(cpu.query_cpu_s);
  const double cpu_max_ms = 1e3 * Max(cpu.query_cpu_s);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::vector<SweepRow> rows;
  for (const double theta_s : thresholds) {
    for (const double relaxation : grid.relaxation) {
      TAGFLEET_ASSIGN_OR_RETURN(ThresholdGraph tg, GraphAtThreshold(pipeline, theta_s, relaxation));
      const std::vector<ClosureReport> closures =
          ReportClosures(pipeline, tg.closures, data.dataset);
      for (const slam::RobustLoss& loss : grid.losses) {
        slam::OptimizerOptions options = pipeline.options().optimizer;
        options.loop_closure_loss = loss;
        TAGFLEET_ASSIGN_OR_RETURN(
            slam::SolveResult solved,
            SolveGraphGuarded(tg.graph, grid.init, options, grid.closure_selection, nullptr));
        SweepRow row;
        row.scenario = data.scenario;
        row.seed = data.seed;
        row.measure = job.measure;
        row.theta_d_m = job.theta_d_m;
        row.theta_s = theta_s;
        row.automatic = job.automatic && std::abs(theta_s - *job.automatic) < 1e-9;
        row.relaxation = relaxation;
        row.loss = loss;
        row.usable = solved.summary.usable;
        row.optimization_s = solved.summary.seconds;
        row.iterations = solved.summary.iterations;
        // An unusable solve leaves the initial guess, the odometry chain: score that.
        const std::vector<slam::Pose2> estimates =
            row.usable ? solved.estimates : tg.graph.Estimates();
        const std::vector<slam::RobotTrajectory> estimate =
            EstimateTrajectories(pipeline, tg.graph, estimates);
        const TruthScores scores = ScoreAgainstTruth(data.dataset, odometry, estimate, closures);
        row.odometry_error_m = scores.has_ground_truth ? scores.odometry.pooled.mean_m : kNaN;
        row.estimate_error_m = scores.has_ground_truth ? scores.estimate.pooled.mean_m : kNaN;
        row.constraints = closures.size();
        row.constraints_with_truth = scores.closures_with_truth;
        row.constraint_error_sum_m = scores.constraint_error_sum_m;
        row.detection_ms_median = det_median_ms;
        row.detection_ms_p99 = det_p99_ms;
        row.detection_ms_max = det_max_ms;
        row.query_cpu_ms_median = cpu_median_ms;
        row.query_cpu_ms_max = cpu_max_ms;
        rows.push_back(std::move(row));
        run_done();
      }
    }
  }
  return rows;
}

}  // namespace

std::optional<double> SweepRow::constraint_error_m() const {
  if (constraints_with_truth == 0) return std::nullopt;
  return constraint_error_sum_m / static_cast<double>(constraints_with_truth);
}

Status SweepGrid::Validate() const {
  if (measures.empty() || theta_d_m.empty() || theta_s.empty() || relaxation.empty() ||
      losses.empty())
    return InvalidArgumentError("every sweep dimension needs at least one value");
  for (double d : theta_d_m)
    if (!(d > 0.0)) return InvalidArgumentError("theta_D values must be > 0");
  for (double s : theta_s)
    if (!(s >= 0.0 && s <= 1.0)) return InvalidArgumentError("theta_S values must lie in [0, 1]");
  for (double r : relaxation)
    if (!(r > 0.0) || !std::isfinite(r)) return InvalidArgumentError("relaxations must be > 0");
  for (const auto& l : losses)
    if (!(l.scale > 0.0)) return InvalidArgumentError("loss scales must be > 0");
  if (!(exclusion_m >= 0.0)) return InvalidArgumentError("exclusion must be >= 0");
  return Status::Ok();
}

size_t SweepGrid::RunsPerDataset() const {
  return measures.size() * theta_d_m.size() * theta_s.size() * relaxation.size() * losses.size();
}

StatusOr<std::vector<SweepRow>> RunSweep(const std::vector<SweepDataset>& datasets,
                                         const io::CalibrationSet& calibration,
                                         const SweepGrid& grid, int threads,
                                         const SweepProgress& progress) {
  TAGFLEET_RETURN_IF_ERROR(grid.Validate());
  if (threads < 1) return InvalidArgumentError("threads must be >= 1");
  // Fail before any work if a model is missing; the automatic thresholds depend only on the model.
  std::map<std::pair<int, double>, std::optional<double>> automatic;
  for (const auto m : grid.measures) {
    for (const double d : grid.theta_d_m) {
      MethodConfig c;
      c.measure = m;
      c.theta_d_m = d;
      TAGFLEET_RETURN_IF_ERROR(FindModel(calibration, c).status());
      if (!grid.automatic_threshold) continue;
      // A model without one (no threshold meets the heading bound) gets no automatic rows; a
      // file without heading statistics is refused, so that the omission is not silent.
      StatusOr<ThetaSChoice> choice = ChooseThetaS(c, calibration);
      if (choice.ok()) {
        automatic[{static_cast<int>(m), d}] = choice->theta_s;
      } else if (choice.status().code() != StatusCode::kNotFound) {
        return choice.status().WithContext(
            fmt::format("{} at theta_D {} m (sweep without the automatic threshold to skip it)",
                        slam::SimilarityMeasureName(m), d));
      }
    }
  }
  std::vector<Job> jobs;
  size_t total = 0;
  for (size_t d = 0; d < datasets.size(); ++d)
    for (const auto m : grid.measures)
      for (const double theta_d : grid.theta_d_m) {
        Job job{d, m, theta_d, automatic[{static_cast<int>(m), theta_d}]};
        size_t thresholds = grid.theta_s.size();
        if (job.automatic && std::none_of(grid.theta_s.begin(), grid.theta_s.end(), [&](double t) {
              return std::abs(t - *job.automatic) < 1e-9;
            }))
          ++thresholds;
        total += thresholds * grid.relaxation.size() * grid.losses.size();
        jobs.push_back(job);
      }

  std::vector<std::optional<StatusOr<std::vector<SweepRow>>>> results(jobs.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  size_t done = 0;
  auto run_done = [&]() {
    std::lock_guard<std::mutex> lock(mu);
    ++done;
    if (progress) progress(done, total);
  };
  auto worker = [&]() {
    for (size_t j = next++; j < jobs.size() && !failed; j = next++) {
      const Job& job = jobs[j];
      auto rows = RunJob(datasets[job.dataset], calibration, grid, job, run_done);
      if (!rows.ok()) {
        failed = true;
        rows = rows.status().WithContext(datasets[job.dataset].scenario + " seed " +
                                         std::to_string(datasets[job.dataset].seed));
      }
      results[j].emplace(std::move(rows));
    }
  };
  const int n = std::min<int>(threads, static_cast<int>(std::max<size_t>(1, jobs.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  std::vector<SweepRow> all;
  all.reserve(total);
  for (auto& r : results) {
    if (!r) continue;  // Skipped after a failure.
    if (!r->ok()) return r->status();
    for (auto& row : r->value()) all.push_back(std::move(row));
  }
  return all;
}

}  // namespace tagfleet::method
