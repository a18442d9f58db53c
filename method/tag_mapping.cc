#include "method/tag_mapping.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "io/csv_reader.h"
#include "io/layout_csv.h"
#include "io/number_format.h"
#include "io/tag_truth_at.h"
#include "io/text_file.h"
#include "slam/eval/rigid_alignment.h"
#include "slam/tagmap/covariance_scale.h"

namespace tagfleet::method {
namespace {

std::vector<Eigen::Vector2d> TruthByTag(const io::Dataset& dataset) {
  std::vector<Eigen::Vector2d> pos(
      dataset.tags.size(), Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (const auto& t : dataset.tag_truth) {
    auto idx = dataset.tags.Find(t.epc);
    if (idx) pos[*idx] = {t.x_m, t.y_m};
  }
  return pos;
}

// The detection model from the inquiries along ground truth (those whose `segment` is not
// `left_out`, if given: one entry per row of training.inquiries), learning from the tags whose
// `truth` is known (NaN: unknown).
StatusOr<slam::DetectionModel> TrainOn(const io::Dataset& training,
                                       std::span<const Eigen::Vector2d> truth,
                                       const slam::DetectionModelOptions& options,
                                       std::span<const int> segment = {}, int left_out = -1) {
  slam::DetectionModelTrainer trainer(static_cast<int>(training.antenna_names.size()), options);
  for (const std::string& robot : training.Robots()) {
    const slam::Trajectory gt = training.GroundTruthOf(robot);
    if (gt.empty()) continue;
    for (const slam::Inquiry* q : training.InquiriesOf(robot)) {
      if (!gt.Covers(q->stamp_s)) continue;
      if (!segment.empty() && segment[q - training.inquiries.data()] == left_out) continue;
      trainer.Add(gt.At(q->stamp_s), q->fingerprint, truth);
    }
  }
  if (trainer.num_inquiries() == 0)
    return InvalidArgumentError("no inquiry of the training set lies within its ground truth");
  return trainer.Fit();
}

// Per row of training.inquiries, its segment of about `segment_m` of path length along its
// robot's ground truth (each robot's path cut into equal parts, numbered across robots), or -1
// outside the ground truth; and the number of segments.
std::pair<std::vector<int>, int> PathSegments(const io::Dataset& training, double segment_m) {
  std::vector<int> segment(training.inquiries.size(), -1);
  int next = 0;
  for (const std::string& robot : training.Robots()) {
    const slam::Trajectory gt = training.GroundTruthOf(robot);
    if (gt.empty()) continue;
    std::vector<const slam::Inquiry*> inquiries;
    std::vector<double> path;
    std::optional<Eigen::Vector2d> last;
    for (const slam::Inquiry* q : training.InquiriesOf(robot)) {
      if (!gt.Covers(q->stamp_s)) continue;
      const Eigen::Vector2d p = gt.At(q->stamp_s).translation();
      path.push_back(path.empty() ? 0.0 : path.back() + (p - *last).norm());
      last = p;
      inquiries.push_back(q);
    }
    if (inquiries.empty()) continue;
    const int parts = std::max(1, static_cast<int>(std::lround(path.back() / segment_m)));
    for (size_t i = 0; i < inquiries.size(); ++i) {
      const int part =
          std::min(parts - 1, static_cast<int>(path[i] / std::max(path.back(), 1e-9) * parts));
      segment[inquiries[i] - training.inquiries.data()] = next + part;
    }
    next += parts;
  }
  return {std::move(segment), next};
}

// The tag map of `dataset` along `trajectories`, with every inquiry's pose variance if
// `uncertainty` is given (see MapTags).
}  // namespace

StatusOr<slam::TagMap> BuildTagMap(const io::Dataset& dataset,
                                   const std::map<std::string, slam::Trajectory>& trajectories,
                                   const slam::DetectionModel& model,
                                   const slam::TagMapOptions& options,
                                   const std::function<void(size_t done, size_t total)>& progress,
                                   const TrajectoryUncertainty* uncertainty, double round_s) {
  if (model.empty()) return InvalidArgumentError("no detection model (calibrate with tags.csv)");
  if (model.num_antennas() != static_cast<int>(dataset.antenna_names.size()))
    return InvalidArgumentError("detection model has " + std::to_string(model.num_antennas()) +
                                " antennas, dataset " +
                                std::to_string(dataset.antenna_names.size()));
  if (!(round_s >= 0.0) || !std::isfinite(round_s))
    return InvalidArgumentError("round length must be finite and >= 0 s");
  slam::TagMap map(model, options);
  struct Added {
    double stamp_s;
    slam::NodeKey key;
    const slam::Inquiry* inquiry;
    slam::Pose2 pose;
    slam::PoseVariance variance;
  };
  std::vector<Added> added;
  const auto robots = dataset.Robots();
  for (uint32_t r = 0; r < robots.size(); ++r) {
    auto it = trajectories.find(robots[r]);
    if (it == trajectories.end() || it->second.empty()) continue;
    const std::vector<const slam::Inquiry*> inquiries = dataset.InquiriesOf(robots[r]);
    std::vector<slam::Pose2> poses;
    for (const slam::Inquiry* q : inquiries) poses.push_back(it->second.At(q->stamp_s));
    std::vector<slam::PoseVariance> variances(inquiries.size());
    if (uncertainty != nullptr && !inquiries.empty()) {
      // Path length along the trajectory at each inquiry, and the inquiries nearest in time to
      // the kept closures' ends of this robot.
      std::vector<double> path(inquiries.size(), 0.0);
      for (size_t i = 1; i < poses.size(); ++i)
        path[i] = path[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
      std::vector<char> anchored(inquiries.size(), 0);
      for (const ClosureEnd& end : uncertainty->anchors) {
        if (end.robot != robots[r]) continue;
        const auto at =
            std::lower_bound(inquiries.begin(), inquiries.end(), end.stamp_s,
                             [](const slam::Inquiry* q, double t) { return q->stamp_s < t; });
        size_t k = static_cast<size_t>(at - inquiries.begin());
        if (k == inquiries.size() || (k > 0 && end.stamp_s - inquiries[k - 1]->stamp_s <
                                                   inquiries[k]->stamp_s - end.stamp_s))
          k = k == 0 ? 0 : k - 1;
        anchored[k] = 1;
      }
      variances = slam::ChainVariances(path, anchored, uncertainty->noise);
    }
    for (uint32_t i = 0; i < inquiries.size(); ++i)
      added.push_back({inquiries[i]->stamp_s, {r, i}, inquiries[i], poses[i], variances[i]});
  }
  auto add = [&](const Added& a) {
    map.AddInquiry(a.key, a.stamp_s, a.inquiry->fingerprint, a.pose);
    if (uncertainty != nullptr)
      map.SetPoseVariance(a.key, a.variance.position_m2, a.variance.heading_rad2);
  };
  if (round_s > 0.0) {
    // As the running mapper sees them: in fleet-time order, a round every round_s.
    std::stable_sort(added.begin(), added.end(),
                     [](const Added& a, const Added& b) { return a.stamp_s < b.stamp_s; });
    double next_round = added.empty() ? 0.0 : added.front().stamp_s + round_s;
    for (size_t k = 0; k < added.size(); ++k) {
      if (added[k].stamp_s >= next_round) {
        map.Recompute();
        while (next_round <= added[k].stamp_s) next_round += round_s;
      }
      add(added[k]);
      if (progress) progress(k, added.size());
    }
    map.Recompute();
    if (progress) progress(added.size(), added.size());
    return map;
  }
  for (const Added& a : added) add(a);
  map.Recompute(nullptr, progress);
  return map;
}

StatusOr<slam::DetectionModel> TrainDetectionModel(const io::Dataset& training,
                                                   const slam::DetectionModelOptions& options) {
  if (!training.has_ground_truth())
    return InvalidArgumentError("detection model training needs ground_truth.csv");
  if (training.tag_truth.empty())
    return InvalidArgumentError("detection model training needs tags.csv");
  return TrainOn(training, TruthByTag(training), options);
}

StatusOr<CovarianceScaleFit> DeriveCovarianceScale(const io::Dataset& training,
                                                   const slam::DetectionModelOptions& options,
                                                   const slam::TagMapOptions& map_options,
                                                   double segment_m) {
  if (!training.has_ground_truth())
    return InvalidArgumentError("deriving the covariance scale needs ground_truth.csv");
  if (training.tag_truth.empty())
    return InvalidArgumentError("deriving the covariance scale needs tags.csv");
  if (!(segment_m > 0.0)) return InvalidArgumentError("segment length must be positive");
  const std::vector<Eigen::Vector2d> truth = TruthByTag(training);
  const auto [segment, segments] = PathSegments(training, segment_m);
  if (segments < 2)
    return InvalidArgumentError("the training drive is shorter than two segments of " +
                                io::FormatDouble(segment_m) + " m");
  std::map<std::string, slam::Trajectory> trajectories;
  for (const auto& r : training.Robots()) trajectories[r] = training.GroundTruthOf(r);
  slam::TagMapOptions unscaled = map_options;
  unscaled.posterior.covariance_scale = 1.0;
  std::vector<slam::CovarianceScaleSample> samples;
  size_t inside = 0;
  const double chi2 = slam::ChiSquare2Quantile(0.95);
  for (int k = 0; k < segments; ++k) {
    TAGFLEET_ASSIGN_OR_RETURN(const slam::DetectionModel model,
                              TrainOn(training, truth, options, segment, k));
    // The segment alone, as a working route would read the tags.
    io::Dataset part = training;
    part.inquiries.clear();
    for (size_t i = 0; i < training.inquiries.size(); ++i)
      if (segment[i] == k) part.inquiries.push_back(training.inquiries[i]);
    TAGFLEET_ASSIGN_OR_RETURN(const slam::TagMap map,
                              BuildTagMap(part, trajectories, model, unscaled, nullptr, nullptr));
    for (const auto& [tag, e] : map.entries()) {
      if (!e.estimate.valid || tag >= truth.size() || std::isnan(truth[tag].x())) continue;
      slam::CovarianceScaleSample sample;
      sample.error = truth[tag] - e.estimate.mean;
      sample.scaled = e.estimate.unscaled_spread;
      sample.fixed = e.estimate.covariance - e.estimate.unscaled_spread;
      const Eigen::Matrix2d& cov = e.estimate.covariance;
      inside += cov.determinant() > 0.0 && sample.error.dot(cov.inverse() * sample.error) <= chi2;
      samples.push_back(sample);
    }
  }
  if (samples.size() < kMinCovarianceScaleTags)
    return InvalidArgumentError("only " + std::to_string(samples.size()) +
                                " training tags mapped, too few to derive the covariance scale");
  CovarianceScaleFit fit;
  fit.scale = slam::FitCovarianceScale(samples, 0.95);
  fit.tags = samples.size();
  fit.segments = segments;
  fit.inside_unscaled = static_cast<double>(inside) / samples.size();
  return fit;
}

StatusOr<slam::DetectionModel> TrainDetectionModelAndScale(
    const io::Dataset& training, const slam::DetectionModelOptions& options,
    CovarianceScaleFit* fit, Status* scale_status) {
  TAGFLEET_ASSIGN_OR_RETURN(slam::DetectionModel model, TrainDetectionModel(training, options));
  StatusOr<CovarianceScaleFit> derived = DeriveCovarianceScale(training, options);
  if (scale_status != nullptr) *scale_status = derived.status();
  if (derived.ok()) {
    model.set_covariance_scale(derived->scale);
    if (fit != nullptr) *fit = *derived;
  }
  return model;
}

std::string DescribeCovarianceScaleFit(const CovarianceScaleFit& fit) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "covariance scale %.3f from %zu tags of %d left-out training segments (%.1f %% "
                "inside their 95 %% ellipse unscaled)",
                fit.scale, fit.tags, fit.segments, 100.0 * fit.inside_unscaled);
  return buf;
}

std::string DescribeCovarianceScale(const slam::TagPosteriorOptions& options,
                                    const slam::DetectionModel& model) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", slam::CovarianceScale(options, model));
  const std::string value = buf;
  if (options.covariance_scale >= 0.0) return value + " (set explicitly)";
  if (model.covariance_scale() > 0.0)
    return value + " (derived from the detection model's training drive)";
  return value +
         " (default: the detection model has none derived, e.g. its training drive was shorter "
         "than two segments or the calibration file predates the field)";
}

slam::ChainNoise ChainNoiseOf(const slam::MotionNoiseModel& motion) {
  slam::ChainNoise noise;
  noise.position_var_per_m = 0.5 * (motion.forward_var_per_m + motion.lateral_var_per_m);
  noise.heading_var_per_m = motion.heading_var_per_m;
  return noise;
}

StatusOr<std::vector<ClosureEnd>> ReadKeptClosureEnds(const std::filesystem::path& path) {
  TAGFLEET_ASSIGN_OR_RETURN(const std::string text, io::ReadTextFile(path));
  io::CsvReader reader(text, path.string());
  enum : size_t { kQueryRobot, kQueryT, kMatchRobot, kMatchT, kStatus };
  TAGFLEET_RETURN_IF_ERROR(
      reader.ReadHeader({"query_robot", "query_t", "match_robot", "match_t", "status"}));
  std::vector<ClosureEnd> ends;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(const bool more, reader.NextRow());
    if (!more) break;
    if (reader.Field(kStatus) != "kept") continue;
    TAGFLEET_ASSIGN_OR_RETURN(const double query_t, reader.FiniteDouble(kQueryT));
    TAGFLEET_ASSIGN_OR_RETURN(const double match_t, reader.FiniteDouble(kMatchT));
    ends.push_back({reader.Field(kQueryRobot), query_t});
    ends.push_back({reader.Field(kMatchRobot), match_t});
  }
  return ends;
}

StatusOr<std::vector<io::TagMapRow>> MapTags(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories,
    const slam::DetectionModel& model, const slam::TagMapOptions& options,
    const std::function<void(size_t done, size_t total)>& progress,
    const TrajectoryUncertainty* uncertainty) {
  TAGFLEET_ASSIGN_OR_RETURN(const slam::TagMap map, BuildTagMap(dataset, trajectories, model,
                                                                options, progress, uncertainty));
  return TagRows(map, dataset.tags, dataset.Robots());
}

std::vector<io::TagChangeLogRow> TagChangeRows(const slam::TagMap& map,
                                               const slam::TagDictionary& tags) {
  std::vector<io::TagChangeLogRow> rows;
  for (const slam::TagChange& c : map.changes()) {
    if (c.tag < tags.size()) rows.push_back({tags.epc(c.tag), c});
  }
  return rows;
}

std::string CountTagChanges(const std::vector<io::TagChangeLogRow>& rows) {
  std::map<slam::TagChangeKind, size_t> n;
  for (const io::TagChangeLogRow& r : rows) ++n[r.change.kind];
  std::string out = std::to_string(rows.size()) + (rows.size() == 1 ? " change" : " changes");
  for (size_t i = 0; i < slam::kTagChangeKinds.size(); ++i) {
    const slam::TagChangeKind k = slam::kTagChangeKinds[i];
    out += (i == 0 ? ": " : ", ") + std::to_string(n[k]) + " " + slam::TagChangeKindName(k);
  }
  return out;
}

std::vector<io::TagMapRow> TagRows(const slam::TagMap& map, const slam::TagDictionary& tags,
                                   const std::vector<std::string>& robots) {
  std::vector<io::TagMapRow> rows;
  for (const auto& [tag, e] : map.entries()) {
    if (!e.estimate.valid || tag >= tags.size()) continue;
    io::TagMapRow row;
    row.epc = tags.epc(tag);
    row.x_m = e.estimate.mean.x();
    row.y_m = e.estimate.mean.y();
    row.cov_xx_m2 = e.estimate.covariance(0, 0);
    row.cov_xy_m2 = e.estimate.covariance(0, 1);
    row.cov_yy_m2 = e.estimate.covariance(1, 1);
    row.n_reads = e.num_reads;
    row.last_seen_s = e.last_seen_s;
    row.last_robot = e.last_robot < robots.size() ? robots[e.last_robot] : "";
    row.num_modes = e.estimate.num_modes;
    row.state = e.state;
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end(),
            [](const io::TagMapRow& a, const io::TagMapRow& b) { return a.epc < b.epc; });
  return rows;
}

TagErrorMetrics EvaluateTags(const std::vector<io::TagMapRow>& rows, const io::Dataset& dataset,
                             const slam::Pose2& map_to_truth) {
  TagErrorMetrics m;
  m.num_estimated = rows.size();
  // With inventory changes, the map is compared with where the tags are at the end.
  double end_s = 0.0;
  for (const slam::Inquiry& q : dataset.inquiries) end_s = std::max(end_s, q.stamp_s);
  const std::vector<io::TagTruth> tags =
      dataset.tag_changes.empty() ? dataset.tag_truth : io::TagTruthAt(dataset, end_s);
  m.num_true_tags = tags.size();
  std::map<slam::Epc, Eigen::Vector2d> truth;
  for (const auto& t : tags) truth[t.epc] = {t.x_m, t.y_m};
  const Eigen::Matrix2d rot = map_to_truth.rotation();
  std::vector<double> errors;
  size_t inside = 0;
  double radius_sum = 0.0;
  for (const auto& r : rows) {
    auto it = truth.find(r.epc);
    if (it == truth.end()) continue;
    const Eigen::Vector2d p = map_to_truth.TransformPoint({r.x_m, r.y_m});
    Eigen::Matrix2d cov;
    cov << r.cov_xx_m2, r.cov_xy_m2, r.cov_xy_m2, r.cov_yy_m2;
    cov = rot * cov * rot.transpose();
    const Eigen::Vector2d err = it->second - p;
    errors.push_back(err.norm());
    if (cov.determinant() > 0.0 && err.dot(cov.inverse() * err) <= 5.991) ++inside;
    m.multimodal += r.num_modes > 1;
    m.unplaced += r.state == slam::TagState::kUnplaced;
    radius_sum += slam::Radius95(cov);
  }
  m.num_compared = errors.size();
  if (errors.empty()) return m;
  std::sort(errors.begin(), errors.end());
  double sum = 0.0;
  for (double e : errors) sum += e;
  m.mean_m = sum / errors.size();
  m.median_m = errors[errors.size() / 2];
  m.p90_m = errors[std::min(errors.size() - 1, static_cast<size_t>(0.9 * errors.size()))];
  m.max_m = errors.back();
  m.inside_95 = static_cast<double>(inside) / errors.size();
  m.mean_radius95_m = radius_sum / errors.size();
  m.radius_to_error = m.mean_m > 0.0 ? m.mean_radius95_m / m.mean_m : 0.0;
  return m;
}

std::optional<slam::Pose2> JointAlignment(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories) {
  std::vector<Eigen::Vector2d> src, dst;
  for (const auto& [robot, traj] : trajectories) {
    const slam::Trajectory gt = dataset.GroundTruthOf(robot);
    if (gt.empty() || traj.empty()) continue;
    for (size_t i = 0; i < traj.size(); ++i) {
      if (!gt.Covers(traj.stamps_s[i])) continue;
      src.push_back(traj.poses[i].translation());
      dst.push_back(gt.At(traj.stamps_s[i]).translation());
    }
  }
  if (src.empty()) return std::nullopt;
  return slam::AlignRigid2d(src, dst);
}

}  // namespace tagfleet::method
