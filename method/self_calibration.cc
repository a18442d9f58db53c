#include "method/self_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "method/evaluation.h"
#include "slam/graph/closure_guard.h"

namespace tagfleet::method {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Path length travelled by one robot's odometry up to a stamp: what the hold-out blocks are cut
// along, identical for the closures and the training pairs.
class PathLength {
 public:
  explicit PathLength(const slam::Trajectory& odometry) : stamps_s_(odometry.stamps_s) {
    double s = 0.0;
    for (size_t i = 0; i < odometry.size(); ++i) {
      if (i > 0) {
        const slam::Pose2& a = odometry.poses[i - 1];
        const slam::Pose2& b = odometry.poses[i];
        s += std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
      }
      cumulative_.push_back(s);
    }
  }
  double At(double stamp_s) const {
    const auto& t = stamps_s_;
    if (t.empty() || stamp_s <= t.front()) return 0.0;
    if (stamp_s >= t.back()) return cumulative_.back();
    const size_t hi =
        static_cast<size_t>(std::upper_bound(t.begin(), t.end(), stamp_s) - t.begin());
    const size_t lo = hi - 1;
    const double w = (stamp_s - t[lo]) / (t[hi] - t[lo]);
    return cumulative_[lo] + w * (cumulative_[hi] - cumulative_[lo]);
  }

 private:
  std::vector<double> stamps_s_;
  std::vector<double> cumulative_;
};

struct RobotOdometry {
  std::string robot;
  slam::Trajectory odometry;
  PathLength path;
};

// Robots with inquiries, in dataset order, each with its odometry.
std::vector<RobotOdometry> RobotsOf(const io::Dataset& dataset) {
  std::vector<RobotOdometry> out;
  for (const std::string& robot : dataset.Robots()) {
    if (dataset.InquiriesOf(robot).empty()) continue;
    slam::Trajectory odometry = dataset.OdometryOf(robot);
    if (odometry.empty()) continue;
    PathLength path(odometry);
    out.push_back({robot, std::move(odometry), std::move(path)});
  }
  return out;
}

// The labels of one solve: every robot's node estimates, and which frame each robot is in.
struct Labelling {
  std::unordered_map<std::string, slam::Trajectory> estimates;  // Nodes' stamps and poses.
  std::unordered_map<std::string, size_t> frame;
  int fold = -1;  // Pairs whose query is in this fold; -1: every pair.
};

int FoldOf(const SelfCalibrateOptions& options, size_t robot_index, double path_m) {
  const auto block = static_cast<int64_t>(std::floor(path_m / options.holdout_block_m));
  return static_cast<int>((block + static_cast<int64_t>(robot_index)) % 2);
}

// The pose at `stamp_s` in the labelling's frame: the last node at or before it, carried on by
// the odometry increment (no interpolation across a node the solve moved).
std::optional<slam::Pose2> LabelAt(const slam::Trajectory& nodes, const slam::Trajectory& odometry,
                                   double stamp_s) {
  if (nodes.empty() || stamp_s < nodes.stamps_s.front() || stamp_s > nodes.stamps_s.back())
    return std::nullopt;
  const auto it = std::upper_bound(nodes.stamps_s.begin(), nodes.stamps_s.end(), stamp_s);
  const size_t a = static_cast<size_t>(it - nodes.stamps_s.begin()) - 1;
  const slam::Pose2 odo_a = odometry.At(nodes.stamps_s[a]);
  return nodes.poses[a] * odo_a.Between(odometry.At(stamp_s));
}

// Training groups (one per frame) labelled by `labelling`; round 0 passes labels == nullptr and
// labels by odometry, each robot in a frame of its own.
std::vector<std::vector<slam::TrainingRun>> GroupsFor(const io::Dataset& dataset,
                                                      const std::vector<RobotOdometry>& robots,
                                                      const SelfCalibrateOptions& options,
                                                      const Labelling* labelling) {
  std::map<size_t, std::vector<slam::TrainingRun>> by_frame;
  for (size_t r = 0; r < robots.size(); ++r) {
    const RobotOdometry& ro = robots[r];
    const slam::Trajectory* nodes = nullptr;
    size_t frame = r;
    if (labelling) {
      const auto est = labelling->estimates.find(ro.robot);
      const auto fr = labelling->frame.find(ro.robot);
      if (est == labelling->estimates.end() || fr == labelling->frame.end()) continue;
      nodes = &est->second;
      frame = fr->second;
    }
    slam::TrainingRun run;
    run.robot = ro.robot;
    for (const slam::Inquiry* q : dataset.InquiriesOf(ro.robot)) {
      if (!ro.odometry.Covers(q->stamp_s)) continue;
      const slam::Pose2 odo = ro.odometry.At(q->stamp_s);
      slam::Pose2 label = odo;
      if (nodes) {
        const std::optional<slam::Pose2> l = LabelAt(*nodes, ro.odometry, q->stamp_s);
        if (!l) continue;
        label = *l;
      }
      const bool query = !labelling || labelling->fold < 0 ||
                         FoldOf(options, r, ro.path.At(q->stamp_s)) == labelling->fold;
      run.inquiries.push_back(*q);
      run.odometry.push_back(odo);
      run.truth.push_back(label);
      run.query.push_back(query);
    }
    // A robot without queries still provides candidates to the others of its frame.
    if (!run.inquiries.empty()) by_frame[frame].push_back(std::move(run));
  }
  std::vector<std::vector<slam::TrainingRun>> groups;
  for (auto& [frame, runs] : by_frame) groups.push_back(std::move(runs));
  return groups;
}

Labelling LabellingOf(const slam::MappingPipeline& pipeline, const slam::PoseGraph& graph,
                      std::span<const slam::Pose2> estimates, int fold) {
  Labelling l;
  l.fold = fold;
  for (slam::RobotTrajectory& r : EstimateTrajectories(pipeline, graph, estimates)) {
    const auto id = pipeline.RobotIndex(r.robot);
    const auto first = graph.FindNode({*id, 0});
    if (!first) continue;
    l.frame[r.robot] = graph.ComponentOf(*first);
    l.estimates[r.robot] = std::move(r.trajectory);
  }
  return l;
}

struct RoundEstimate {
  std::vector<Labelling> labellings;
  size_t closures = 0;
  size_t dropped = 0;
  size_t frames = 0;
  std::optional<double> truth_error_m;
};

MethodConfig ConfigFor(const io::CalibrationSet& calibration, const std::vector<ModelSpec>& specs,
                       const SelfCalibrateOptions& options) {
  MethodConfig config = RecommendedConfig();
  config.exclusion_m = options.calibrate.exclusion_m;
  if (!calibration.Find(config.measure, config.theta_d_m)) {
    config.measure = specs.front().measure;
    config.theta_d_m = specs.front().theta_d_m;
  }
  return config;
}

// The method on the current calibration, as Evaluate runs it (detection, the guarded solve),
// and the labellings of its pairs.
StatusOr<RoundEstimate> Estimate(const io::Dataset& dataset,
                                 const std::vector<RobotOdometry>& robots,
                                 const io::CalibrationSet& calibration,
                                 const std::vector<ModelSpec>& specs,
                                 const SelfCalibrateOptions& options) {
  const MethodConfig config = ConfigFor(calibration, specs, options);
  TAGFLEET_ASSIGN_OR_RETURN(auto pipeline_or, RunDetection(dataset, calibration, config));
  const slam::MappingPipeline& pipeline = *pipeline_or;
  const slam::PoseGraph& graph = pipeline.graph();
  const slam::OptimizerOptions& optimizer = pipeline.options().optimizer;
  ClosureGuardReport guard;
  TAGFLEET_ASSIGN_OR_RETURN(
      slam::SolveResult solved,
      SolveGraphGuarded(graph, config.init, optimizer, EffectiveClosureSelection(config), &guard));
  if (!solved.summary.usable)
    return InternalError("the optimiser found no usable solution: " + solved.summary.message);

  RoundEstimate out;
  out.closures = pipeline.loop_closures().size();
  out.dropped = guard.dropped.size();
  if (dataset.has_ground_truth()) {
    const auto estimates = EstimateTrajectories(pipeline, graph, solved.estimates);
    const TruthScores s = ScoreAgainstTruth(dataset, OdometryTrajectories(pipeline), estimates, {});
    out.truth_error_m = s.estimate.joint.mean_m;
  }

  // Loop-closure edges in graph order are the pipeline's closures in record order.
  std::vector<size_t> closure_edges;
  for (size_t e = 0; e < graph.num_edges(); ++e)
    if (graph.edges()[e].kind == slam::EdgeKind::kLoopClosure) closure_edges.push_back(e);
  if (closure_edges.size() != pipeline.loop_closures().size())
    return InternalError("loop-closure edges and records differ in number");
  std::vector<bool> drop(graph.num_edges(), false);
  for (const size_t k : guard.dropped) drop[closure_edges[k]] = true;

  std::unordered_map<std::string, size_t> robot_index;
  for (size_t r = 0; r < robots.size(); ++r) robot_index[robots[r].robot] = r;
  std::vector<int> closure_fold(closure_edges.size(), 0);
  for (size_t k = 0; k < closure_edges.size(); ++k) {
    const slam::LoopClosureRecord& c = pipeline.loop_closures()[k];
    const auto it = robot_index.find(pipeline.robots()[c.query.robot]);
    if (it == robot_index.end()) return InternalError("a closure's robot has no odometry");
    closure_fold[k] = FoldOf(options, it->second, robots[it->second].path.At(c.query_stamp_s));
  }

  const auto count_frames = [&](const Labelling& l) {
    std::vector<size_t> f;
    for (const auto& [robot, frame] : l.frame) f.push_back(frame);
    std::sort(f.begin(), f.end());
    return static_cast<size_t>(std::unique(f.begin(), f.end()) - f.begin());
  };
  if (!options.holdout) {
    TAGFLEET_ASSIGN_OR_RETURN(slam::PoseGraph kept,
                              slam::GraphWithoutEdges(graph, solved.estimates, drop));
    out.labellings.push_back(LabellingOf(pipeline, kept, solved.estimates, -1));
    out.frames = count_frames(out.labellings.back());
    return out;
  }
  for (int fold = 0; fold < 2; ++fold) {
    std::vector<bool> drop_fold = drop;
    for (size_t k = 0; k < closure_edges.size(); ++k)
      if (closure_fold[k] == fold) drop_fold[closure_edges[k]] = true;
    TAGFLEET_ASSIGN_OR_RETURN(slam::PoseGraph held_out,
                              slam::GraphWithoutEdges(graph, solved.estimates, drop_fold));
    // From the full solution: the hold-out only has to give up what the fold's closures pulled.
    TAGFLEET_ASSIGN_OR_RETURN(slam::SolveResult s,
                              SolveGraph(held_out, slam::InitMethod::kAsGiven, optimizer));
    if (!s.summary.usable)
      return InternalError("the optimiser found no usable hold-out solution: " + s.summary.message);
    out.labellings.push_back(LabellingOf(pipeline, held_out, s.estimates, fold));
  }
  // The robots the method itself joined (the hold-out folds may split them further).
  TAGFLEET_ASSIGN_OR_RETURN(slam::PoseGraph kept,
                            slam::GraphWithoutEdges(graph, solved.estimates, drop));
  out.frames = count_frames(LabellingOf(pipeline, kept, solved.estimates, -1));
  return out;
}

void SigmaChanges(const slam::SimilarityCalibration& a, const slam::SimilarityCalibration& b,
                  const std::string& name, double* largest, std::string* where) {
  const auto& ba = a.bins();
  const auto& bb = b.bins();
  for (size_t i = 0; i < std::max(ba.size(), bb.size()); ++i) {
    const bool ua = i < ba.size() && ba[i].usable;
    const bool ub = i < bb.size() && bb[i].usable;
    if (!ua && !ub) continue;
    const slam::CalibrationBin& bin = i < bb.size() ? bb[i] : ba[i];
    const std::string at = fmt::format("{} bin [{:.1f}, {:.1f})", name, bin.lo, bin.hi);
    if (ua != ub) {
      if (1.0 > *largest) {
        *largest = 1.0;
        *where = at + (ub ? " became usable" : " became unusable");
      }
      continue;
    }
    const double d = std::abs(bb[i].sigma_distance_m() / ba[i].sigma_distance_m() - 1.0);
    const double t = std::abs(bb[i].sigma_angle_rad() / ba[i].sigma_angle_rad() - 1.0);
    if (d > *largest) {
      *largest = d;
      *where = at + fmt::format(" sigma_dist {:.3f} -> {:.3f} m", ba[i].sigma_distance_m(),
                                bb[i].sigma_distance_m());
    }
    if (t > *largest) {
      *largest = t;
      *where = at + fmt::format(" sigma_angle {:.3f} -> {:.3f} rad", ba[i].sigma_angle_rad(),
                                bb[i].sigma_angle_rad());
    }
  }
}

}  // namespace

Status SelfCalibrateOptions::Validate() const {
  if (max_rounds < 1) return InvalidArgumentError("max rounds must be >= 1");
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return InvalidArgumentError("tolerance must be a positive fraction");
  if (!(holdout_block_m > 0.0) || !std::isfinite(holdout_block_m))
    return InvalidArgumentError("hold-out block must be > 0 m");
  return Status::Ok();
}

double LargestSigmaChange(const io::CalibrationSet& before, const io::CalibrationSet& after,
                          std::string* where) {
  double largest = 0.0;
  std::string at;
  for (const io::CalibrationModel& m : after.models) {
    const io::CalibrationModel* p = before.Find(m.measure, m.theta_d_m);
    const std::string name =
        fmt::format("{}@{}m", slam::SimilarityMeasureName(m.measure), m.theta_d_m);
    if (!p) {
      largest = 1.0;
      at = name + " is new";
      continue;
    }
    SigmaChanges(p->calibration, m.calibration, name, &largest, &at);
    if (p->mirrored && m.mirrored)
      SigmaChanges(*p->mirrored, *m.mirrored, name + " mirrored", &largest, &at);
  }
  if (where) *where = at;
  return largest;
}

StatusOr<SelfCalibrationResult> SelfCalibrateDataset(const io::Dataset& training,
                                                     const std::vector<ModelSpec>& specs,
                                                     const SelfCalibrateOptions& options,
                                                     const SelfCalibrationProgress& progress) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (specs.empty()) return InvalidArgumentError("no model to calibrate");
  const std::vector<RobotOdometry> robots = RobotsOf(training);
  if (robots.empty())
    return FailedPreconditionError("the training dataset has no robot with odometry and inquiries");

  const auto fit = [&](const std::vector<std::vector<slam::TrainingRun>>& groups,
                       SelfCalibrationRound* round) -> StatusOr<io::CalibrationSet> {
    TAGFLEET_ASSIGN_OR_RETURN(io::CalibrationSet set,
                              CalibrateRuns(training, groups, specs, options.calibrate));
    set.motion_noise = options.motion_noise.value_or(slam::MotionNoiseModel{});
    set.motion_noise.relaxation = slam::MotionNoiseModel{}.relaxation;
    round->pairs = set.models.front().num_pairs;
    for (const slam::CalibrationBin& b : set.models.front().calibration.bins())
      round->sigma_m.push_back(b.usable ? b.sigma_distance_m()
                                        : std::numeric_limits<double>::quiet_NaN());
    return set;
  };

  SelfCalibrationResult result;
  auto start = std::chrono::steady_clock::now();
  SelfCalibrationRound round0;
  round0.frames = robots.size();
  TAGFLEET_ASSIGN_OR_RETURN(io::CalibrationSet current,
                            fit(GroupsFor(training, robots, options, nullptr), &round0));
  round0.seconds = SecondsSince(start);
  result.rounds.push_back(round0);
  if (progress) progress(round0);

  double change = std::numeric_limits<double>::infinity();
  for (int r = 1; r <= options.max_rounds; ++r) {
    start = std::chrono::steady_clock::now();
    SelfCalibrationRound round;
    round.round = r;
    StatusOr<RoundEstimate> estimate = Estimate(training, robots, current, specs, options);
    if (!estimate.ok())
      return estimate.status().WithContext(fmt::format("self-calibration round {}", r));
    std::vector<std::vector<slam::TrainingRun>> groups;
    for (const Labelling& l : estimate->labellings)
      for (auto& g : GroupsFor(training, robots, options, &l)) groups.push_back(std::move(g));
    StatusOr<io::CalibrationSet> next = fit(groups, &round);
    if (!next.ok()) return next.status().WithContext(fmt::format("self-calibration round {}", r));
    round.closures = estimate->closures;
    round.dropped = estimate->dropped;
    round.frames = estimate->frames;
    round.truth_error_m = estimate->truth_error_m;
    change = LargestSigmaChange(current, *next, &round.change_at);
    round.change = change;
    round.seconds = SecondsSince(start);
    current = std::move(next).value();
    result.rounds.push_back(round);
    if (progress) progress(round);
    if (change < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  io::SelfCalibrationRecord record;
  record.rounds = static_cast<int>(result.rounds.size()) - 1;
  record.last_change = change;
  record.tolerance = options.tolerance;
  record.converged = result.converged;
  record.holdout = options.holdout;
  current.self_calibration = record;
  current.training_dataset = options.calibrate.training_dataset;
  result.calibration = std::move(current);
  return result;
}

std::string NotConvergedMessage(const SelfCalibrationResult& result,
                                const SelfCalibrateOptions& options) {
  const SelfCalibrationRound& last = result.rounds.back();
  return fmt::format(
      "self-calibration did not converge in {} round(s): the largest sigma change of the last "
      "round was {:.1f}% ({}), the tolerance {:.1f}%",
      last.round, 100.0 * last.change.value_or(std::numeric_limits<double>::infinity()),
      last.change_at.empty() ? "no usable bin" : last.change_at, 100.0 * options.tolerance);
}

}  // namespace tagfleet::method
