#include "method/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <unordered_map>

#include "slam/graph/initialization.h"

namespace tagfleet::method {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::optional<double> TruthScores::mean_constraint_error_m() const {
  if (closures_with_truth == 0) return std::nullopt;
  return constraint_error_sum_m / static_cast<double>(closures_with_truth);
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2 == 1) return values[mid];
  const double upper = values[mid];
  return 0.5 * (*std::max_element(values.begin(), values.begin() + mid) + upper);
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const size_t k = std::max<size_t>(1, static_cast<size_t>(rank)) - 1;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

double Max(std::span<const double> values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

std::vector<slam::RobotTrajectory> OdometryTrajectories(const slam::MappingPipeline& pipeline) {
  std::vector<slam::RobotTrajectory> out;
  for (const std::string& robot : pipeline.robots()) {
    slam::RobotTrajectory r{robot, {}};
    for (const slam::StampedPose& p : pipeline.OdometryAtNodes(robot)) {
      r.trajectory.stamps_s.push_back(p.stamp_s);
      r.trajectory.poses.push_back(p.pose);
    }
    if (!r.trajectory.empty()) out.push_back(std::move(r));
  }
  return out;
}

std::vector<slam::RobotTrajectory> EstimateTrajectories(const slam::MappingPipeline& pipeline,
                                                        const slam::PoseGraph& graph,
                                                        std::span<const slam::Pose2> estimates) {
  std::vector<slam::RobotTrajectory> out;
  const auto& robots = pipeline.robots();
  for (uint32_t id = 0; id < robots.size(); ++id) {
    slam::RobotTrajectory r{robots[id], {}};
    for (const slam::StampedPose& p : pipeline.InquiryPoses(id, graph, estimates)) {
      r.trajectory.stamps_s.push_back(p.stamp_s);
      r.trajectory.poses.push_back(p.pose);
    }
    if (!r.trajectory.empty()) out.push_back(std::move(r));
  }
  return out;
}

std::vector<ClosureReport> ReportClosures(const slam::MappingPipeline& pipeline,
                                          std::span<const size_t> which,
                                          const io::Dataset& dataset) {
  std::unordered_map<std::string, slam::Trajectory> truth;
  if (dataset.has_ground_truth())
    for (const std::string& robot : pipeline.robots()) truth[robot] = dataset.GroundTruthOf(robot);
  auto true_position = [&](const std::string& robot,
                           double stamp_s) -> std::optional<Eigen::Vector2d> {
    const auto it = truth.find(robot);
    if (it == truth.end() || !it->second.Covers(stamp_s)) return std::nullopt;
    return it->second.At(stamp_s).translation();
  };
  std::vector<ClosureReport> out;
  const auto& records = pipeline.loop_closures();
  const auto& robots = pipeline.robots();
  for (const size_t k : which) {
    const slam::LoopClosureRecord& rec = records[k];
    ClosureReport r;
    r.query_robot = robots[rec.query.robot];
    r.query_stamp_s = rec.query_stamp_s;
    r.match_robot = robots[rec.match.robot];
    r.match_stamp_s = rec.match_stamp_s;
    r.similarity = rec.similarity;
    r.bin = rec.bin;
    r.mirrored = rec.mirrored;
    const auto a = true_position(r.query_robot, r.query_stamp_s);
    const auto b = true_position(r.match_robot, r.match_stamp_s);
    if (a && b) r.true_distance_m = (*a - *b).norm();
    out.push_back(std::move(r));
  }
  return out;
}

TruthScores ScoreAgainstTruth(const io::Dataset& dataset,
                              std::span<const slam::RobotTrajectory> odometry,
                              std::span<const slam::RobotTrajectory> estimates,
                              std::span<const ClosureReport> closures) {
  TruthScores s;
  s.has_ground_truth = dataset.has_ground_truth();
  if (!s.has_ground_truth) return s;
  std::vector<slam::RobotTrajectory> truth;
  for (const auto& r : estimates) truth.push_back({r.robot, dataset.GroundTruthOf(r.robot)});
  s.odometry = slam::EvaluateTrajectories(odometry, truth);
  s.estimate = slam::EvaluateTrajectories(estimates, truth);
  for (const ClosureReport& c : closures) {
    if (!c.true_distance_m) continue;
    ++s.closures_with_truth;
    s.constraint_error_sum_m += *c.true_distance_m;
  }
  return s;
}

StatusOr<slam::SolveResult> SolveGraph(const slam::PoseGraph& graph, slam::InitMethod init,
                                       const slam::OptimizerOptions& options) {
  slam::PoseGraph copy = graph;
  TAGFLEET_RETURN_IF_ERROR(slam::Initialize(copy, init));
  return slam::Solve(copy, options);
}

StatusOr<slam::SolveResult> SolveGraphGuarded(const slam::PoseGraph& graph, slam::InitMethod init,
                                              const slam::OptimizerOptions& options,
                                              ClosureSelection selection,
                                              ClosureGuardReport* report,
                                              std::span<const double> node_time_s) {
  slam::PoseGraph copy = graph;
  TAGFLEET_RETURN_IF_ERROR(slam::Initialize(copy, init));
  ClosureGuardReport r;
  r.selection = selection;
  r.rounds = 1;
  if (selection == ClosureSelection::kNone) {
    if (report) *report = std::move(r);
    return slam::Solve(copy, options);
  }
  std::vector<size_t> closure_of(copy.num_edges(), 0);
  size_t k = 0;
  for (size_t e = 0; e < copy.num_edges(); ++e)
    if (copy.edges()[e].kind == slam::EdgeKind::kLoopClosure) closure_of[e] = k++;
  auto drop = [&](size_t edge, double chi2, std::string reason) {
    r.dropped.push_back(closure_of[edge]);
    r.chi2.push_back(chi2);
    r.reason.push_back(std::move(reason));
  };
  auto chi2_reason = [](const char* what, double chi2, double bound) {
    char s[96];
    std::snprintf(s, sizeof(s), "%schi2 %.1f > %.2f after the solve", what, chi2, bound);
    return std::string(s);
  };
  slam::SolveResult solved;
  if (selection == ClosureSelection::kGnc) {
    TAGFLEET_ASSIGN_OR_RETURN(auto gnc, slam::SolveWithGncTls(copy, options));
    for (size_t i = 0; i < gnc.rejected.size(); ++i)
      drop(gnc.rejected[i], gnc.rejected_chi2[i],
           chi2_reason("GNC-TLS weight 0, ", gnc.rejected_chi2[i], slam::GncOptions{}.chi2_bound));
    r.rounds = gnc.solves;
    solved = std::move(gnc.solve);
  } else if (selection == ClosureSelection::kSequential) {
    TAGFLEET_ASSIGN_OR_RETURN(auto seq,
                              slam::SolveWithSequentialClosureGuard(copy, options, node_time_s));
    for (size_t i = 0; i < seq.dropped.size(); ++i)
      drop(seq.dropped[i], seq.dropped_chi2[i],
           chi2_reason("in arrival order, ", seq.dropped_chi2[i],
                       slam::ClosureGuardOptions{}.chi2_bound));
    r.rounds = seq.rounds;
    solved = std::move(seq.solve);
  } else {
    // PCM first (kPcm), then the guard on the closures left; `edge_of` maps the pruned graph's
    // edges back to `copy`'s.
    const slam::PoseGraph* guarded_graph = &copy;
    slam::PoseGraph pruned;
    std::vector<size_t> edge_of(copy.num_edges());
    std::iota(edge_of.begin(), edge_of.end(), size_t{0});
    if (selection == ClosureSelection::kPcm) {
      TAGFLEET_ASSIGN_OR_RETURN(auto pcm, slam::SelectPairwiseConsistentClosures(copy));
      std::vector<bool> rejected(copy.num_edges(), false);
      for (size_t i = 0; i < pcm.rejected.size(); ++i) {
        rejected[pcm.rejected[i]] = true;
        drop(pcm.rejected[i], std::nan(""),
             "outside the largest pairwise-consistent set (" +
                 std::to_string(pcm.rejected_conflicts[i]) + " conflicts)");
      }
      TAGFLEET_ASSIGN_OR_RETURN(pruned, slam::GraphWithoutEdges(copy, copy.Estimates(), rejected));
      edge_of.clear();
      for (size_t e = 0; e < copy.num_edges(); ++e)
        if (!rejected[e]) edge_of.push_back(e);
      guarded_graph = &pruned;
    }
    TAGFLEET_ASSIGN_OR_RETURN(auto guarded, slam::SolveWithClosureGuard(*guarded_graph, options));
    for (size_t i = 0; i < guarded.dropped.size(); ++i)
      drop(edge_of[guarded.dropped[i]], guarded.dropped_chi2[i],
           chi2_reason("", guarded.dropped_chi2[i], slam::ClosureGuardOptions{}.chi2_bound));
    r.rounds = guarded.rounds;
    solved = std::move(guarded.solve);
  }
  if (report) *report = std::move(r);
  return solved;
}

StatusOr<std::unique_ptr<slam::MappingPipeline>> RunDetection(
    const io::Dataset& dataset, const io::CalibrationSet& calibration, const MethodConfig& config,
    const FeedProgress& progress, FeedCpuTimes* cpu_times, MirrorSetup* mirror,
    ThetaSChoice* theta_s, const StartPriors& start) {
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  if (dataset.antenna_names.empty())
    return InvalidArgumentError("the dataset names no antenna (rfid.jsonl has no reads)");
  if (dataset.inquiries.empty()) return InvalidArgumentError("the dataset has no inquiries");
  TAGFLEET_ASSIGN_OR_RETURN(
      MethodPipeline made,
      MakeMethodPipeline(config, calibration, dataset.antenna_names, dataset.antenna_mounts));
  if (mirror) *mirror = made.mirror;
  if (theta_s) *theta_s = made.theta_s;
  TAGFLEET_RETURN_IF_ERROR(CheckStartPoseRobots(start.poses, dataset.Robots()));
  TAGFLEET_RETURN_IF_ERROR(SetStartPriors(start, *made.pipeline));
  TAGFLEET_RETURN_IF_ERROR(FeedDataset(dataset, *made.pipeline, progress, cpu_times));
  return std::move(made.pipeline);
}

std::vector<std::optional<slam::Pose2>> TrueNodePoses(const slam::MappingPipeline& pipeline,
                                                      const slam::PoseGraph& graph,
                                                      const io::Dataset& dataset) {
  std::vector<std::optional<slam::Pose2>> out(graph.num_nodes());
  if (!dataset.has_ground_truth()) return out;
  std::vector<slam::Trajectory> truth;
  for (const std::string& robot : pipeline.robots()) truth.push_back(dataset.GroundTruthOf(robot));
  for (size_t n = 0; n < graph.num_nodes(); ++n) {
    const slam::NodeKey key = graph.node(n).key;
    if (key.robot >= truth.size()) continue;
    const auto& nodes = pipeline.history().nodes(key.robot);
    if (key.index >= nodes.size()) continue;
    const double stamp_s = nodes[key.index].stamp_s;
    if (truth[key.robot].Covers(stamp_s)) out[n] = truth[key.robot].At(stamp_s);
  }
  return out;
}

StatusOr<EvaluationResult> Evaluate(const io::Dataset& dataset,
                                    const io::CalibrationSet& calibration,
                                    const MethodConfig& config, const EvaluateProgress& progress,
                                    const OutlierInjectionOptions& injection,
                                    const StartPriors& start_priors) {
  TAGFLEET_RETURN_IF_ERROR(injection.Validate());
  if (injection.enabled() && !dataset.has_ground_truth())
    return InvalidArgumentError("injecting wrong loop closures needs the dataset's ground truth");
  const auto start = std::chrono::steady_clock::now();
  EvaluationResult result;
  result.config = config;
  result.start = start_priors;
  FeedCpuTimes cpu;
  TAGFLEET_ASSIGN_OR_RETURN(auto pipeline_or,
                            RunDetection(dataset, calibration, config, progress.feed, &cpu,
                                         &result.mirror, &result.theta_s, start_priors));
  slam::MappingPipeline& pipeline = *pipeline_or;
  result.timings.feed_s = SecondsSince(start);

  const auto solve_start = std::chrono::steady_clock::now();
  slam::OptimizerOptions optimizer = pipeline.options().optimizer;
  optimizer.progress = progress.optimizer;
  const slam::PoseGraph* to_solve = &pipeline.graph();
  InjectionResult injected;
  result.outliers.options = injection;
  if (injection.enabled()) {
    TAGFLEET_ASSIGN_OR_RETURN(
        injected, InjectOutliers(pipeline.graph(),
                                 TrueNodePoses(pipeline, pipeline.graph(), dataset), injection));
    result.outliers.requested = injected.requested;
    result.outliers.injected = injected.injected;
    result.outliers.rejected.assign(injected.injected.size(), false);
    to_solve = &injected.graph;
  }
  const ClosureSelection selection = EffectiveClosureSelection(config);
  // Only the sequential guard orders closures by time.
  std::vector<double> node_time_s;
  if (selection == ClosureSelection::kSequential) {
    node_time_s.resize(to_solve->num_nodes());
    for (size_t n = 0; n < node_time_s.size(); ++n) {
      const slam::NodeKey key = to_solve->node(n).key;
      node_time_s[n] = pipeline.history().nodes(key.robot)[key.index].stamp_s;
    }
  }
  TAGFLEET_ASSIGN_OR_RETURN(
      slam::SolveResult solved,
      SolveGraphGuarded(*to_solve, config.init, optimizer, selection, &result.guard, node_time_s));
  result.optimizer = solved.summary;
  if (!solved.summary.usable)
    return InternalError("the optimiser found no usable solution: " + solved.summary.message);
  pipeline.ApplySolution(solved.estimates);
  result.timings.optimization_s = SecondsSince(solve_start);

  const slam::PoseGraph& graph = pipeline.graph();
  result.graph = std::make_shared<const slam::PoseGraph>(graph);
  result.odometry = OdometryTrajectories(pipeline);
  result.estimates = EstimateTrajectories(pipeline, graph, graph.Estimates());
  for (const auto& r : result.estimates) result.robots.push_back(r.robot);
  std::vector<size_t> all(pipeline.loop_closures().size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  result.closures = ReportClosures(pipeline, all, dataset);
  // The guard names closure edges by their order among the graph's closure edges; injected
  // closures follow the pipeline's. With place reduction a record may have no edge (both of its
  // inquiries hang off one node).
  std::vector<size_t> record_of_closure_edge;
  {
    std::vector<size_t> record_of_edge(graph.num_edges(), slam::LoopClosureRecord::kNoEdge);
    for (size_t k = 0; k < pipeline.loop_closures().size(); ++k)
      if (const size_t e = pipeline.loop_closures()[k].edge; e < record_of_edge.size())
        record_of_edge[e] = k;
    for (size_t e = 0; e < graph.num_edges(); ++e)
      if (graph.edges()[e].kind == slam::EdgeKind::kLoopClosure)
        record_of_closure_edge.push_back(record_of_edge[e]);
  }
  for (size_t k = 0; k < result.guard.dropped.size(); ++k) {
    const size_t c = result.guard.dropped[k];
    if (c >= record_of_closure_edge.size()) {
      result.outliers.rejected[c - record_of_closure_edge.size()] = true;
      continue;
    }
    ++result.outliers.real_dropped;
    if (const size_t rec = record_of_closure_edge[c]; rec < result.closures.size())
      result.closures[rec].rejected_reason = result.guard.reason[k];
  }
  result.scores = ScoreAgainstTruth(dataset, result.odometry, result.estimates, result.closures);
  result.stats = pipeline.stats();
  result.nodes = graph.num_nodes();
  std::set<size_t> frames;
  for (const auto& robot : result.robots) {
    const auto id = pipeline.RobotIndex(robot);
    if (const auto n = graph.FindNode({*id, 0})) frames.insert(graph.ComponentOf(*n));
  }
  result.frames = frames.size();

  const auto& det = result.stats.detection_seconds;
  result.timings.detection_median_s = Median(det);
  result.timings.detection_p99_s = Quantile(det, 0.99);
  result.timings.detection_max_s = Max(det);
  for (double d : det) {
    result.timings.detection_total_s += d;
    result.timings.detection_over_10ms += d > 0.010 ? 1 : 0;
  }
  result.timings.query_cpu_median_s = Median(cpu.query_cpu_s);
  result.timings.query_cpu_p99_s = Quantile(cpu.query_cpu_s, 0.99);
  result.timings.query_cpu_max_s = Max(cpu.query_cpu_s);
  result.timings.total_s = SecondsSince(start);
  return result;
}

}  // namespace tagfleet::method
