#ifndef TAGFLEET_METHOD_EVALUATION_H_
#define TAGFLEET_METHOD_EVALUATION_H_

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "method/dataset_runs.h"
#include "method/method_config.h"
#include "method/method_pipeline.h"
#include "method/opposite_direction.h"
#include "method/outlier_injection.h"
#include "method/start_priors.h"
#include "slam/eval/trajectory_evaluation.h"
#include "slam/graph/closure_guard.h"
#include "slam/graph/gnc_solver.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pairwise_consistency.h"
#include "slam/graph/sequential_closure_guard.h"
#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::method {

// One loop-closure constraint as reported: both nodes by robot and stamp, and how far apart the
// robot truly was (Fig. 5's quantity: the error a zero-displacement edge introduces).
struct ClosureReport {
  std::string query_robot;
  double query_stamp_s = 0.0;
  std::string match_robot;
  double match_stamp_s = 0.0;
  double similarity = 0.0;
  int bin = -1;
  std::optional<double> true_distance_m;  // Both stamps within their robots' ground truth.
  bool mirrored = false;                  // Heading hypothesis: opposite passes (pi).
  // Why the closure guard dropped it after the solve; empty if kept.
  std::string rejected_reason;
};

// Scores of one solved graph against ground truth (Sect. V-B: mean Cartesian residual per node
// after rigid alignment).
struct TruthScores {
  bool has_ground_truth = false;
  // Odometry at the nodes, each robot aligned on its own (its frame is unrelated to the others).
  slam::FleetEvaluation odometry;
  // The estimate per robot, pooled, and jointly (one alignment for the fleet).
  slam::FleetEvaluation estimate;
  size_t closures_with_truth = 0;
  double constraint_error_sum_m = 0.0;
  // Mean true distance between linked nodes; nullopt without closures with truth.
  std::optional<double> mean_constraint_error_m() const;
};

// Every robot's nodes at their odometry poses (own frame).
std::vector<slam::RobotTrajectory> OdometryTrajectories(const slam::MappingPipeline& pipeline);
// Every robot's nodes at `estimates` (indexed like `graph`'s nodes, whose keys are the
// pipeline's).
std::vector<slam::RobotTrajectory> EstimateTrajectories(const slam::MappingPipeline& pipeline,
                                                        const slam::PoseGraph& graph,
                                                        std::span<const slam::Pose2> estimates);
// Reports of the pipeline's loop closures `which` (indices into loop_closures()).
std::vector<ClosureReport> ReportClosures(const slam::MappingPipeline& pipeline,
                                          std::span<const size_t> which,
                                          const io::Dataset& dataset);
TruthScores ScoreAgainstTruth(const io::Dataset& dataset,
                              std::span<const slam::RobotTrajectory> odometry,
                              std::span<const slam::RobotTrajectory> estimates,
                              std::span<const ClosureReport> closures);

// Solves a copy of `graph`, first initialised by `init`.
[[nodiscard]] StatusOr<slam::SolveResult> SolveGraph(const slam::PoseGraph& graph,
                                                     slam::InitMethod init,
                                                     const slam::OptimizerOptions& options);

// The pipeline for `config` with the calibration's matching model, fed the whole dataset.
// Fails with a clear message if the calibration lacks the model or the data are unusable.
[[nodiscard]] StatusOr<std::unique_ptr<slam::MappingPipeline>> RunDetection(
    const io::Dataset& dataset, const io::CalibrationSet& calibration, const MethodConfig& config,
    const FeedProgress& progress = {}, FeedCpuTimes* cpu_times = nullptr,
    MirrorSetup* mirror = nullptr, ThetaSChoice* theta_s = nullptr,
    const StartPriors& start_priors = {});

// What the closure selection did to the final solve.
struct ClosureGuardReport {
  ClosureSelection selection = ClosureSelection::kNone;
  std::vector<size_t> dropped;      // Indices into the graph's loop-closure edges, in edge order.
  std::vector<double> chi2;         // Each one's χ² when it was dropped (NaN: by PCM).
  std::vector<std::string> reason;  // Why each was dropped, for loop_closures.csv.
  // Guard and PCM: solves run (1: nothing was dropped). GNC: weighted solves of the schedule
  // plus the first and the final one. None: 1.
  int rounds = 0;
};

// SolveGraph, then the closure selection `selection` from its solution
// (slam::SolveWithClosureGuard, slam::SolveWithGncTls, or slam::SelectPairwiseConsistentClosures
// before the guard); closures are reported by their index in the graph's loop-closure edges (the
// pipeline's record order, then any edge appended after them).
[[nodiscard]] StatusOr<slam::SolveResult> SolveGraphGuarded(
    const slam::PoseGraph& graph, slam::InitMethod init, const slam::OptimizerOptions& options,
    ClosureSelection selection, ClosureGuardReport* report,
    std::span<const double> node_time_s = {});

// Wrong closures injected before the solve (measurement only) and what the selection made of
// them.
struct OutlierReport {
  OutlierInjectionOptions options;  // fraction 0: nothing was injected.
  size_t requested = 0;
  std::vector<InjectedClosure> injected;
  std::vector<bool> rejected;  // Per injected closure: dropped by the closure selection.
  size_t real_dropped = 0;     // The pipeline's own closures dropped by the selection.
};

// Each graph node's true pose from the dataset's ground truth at the node's stamp (nullopt
// where the robot has none), indexed like `graph`'s nodes, whose keys are the pipeline's.
std::vector<std::optional<slam::Pose2>> TrueNodePoses(const slam::MappingPipeline& pipeline,
                                                      const slam::PoseGraph& graph,
                                                      const io::Dataset& dataset);

struct EvaluationTimings {
  double feed_s = 0.0;              // Building the graph: fingerprints, detection, edges.
  double detection_median_s = 0.0;  // Per combined fingerprint (query).
  double detection_p99_s = 0.0;
  double detection_max_s = 0.0;
  double detection_total_s = 0.0;
  // Queries slower than the paper's bound ("less than 10 ms", Sect. VI).
  size_t detection_over_10ms = 0;
  // Thread CPU time per new fingerprint (FeedCpuTimes): immune to preemption.
  double query_cpu_median_s = 0.0;
  double query_cpu_p99_s = 0.0;
  double query_cpu_max_s = 0.0;
  double optimization_s = 0.0;  // Initialisation and solve.
  double total_s = 0.0;
};

struct EvaluationResult {
  MethodConfig config;
  std::vector<std::string> robots;  // Robots with nodes, dataset order.
  std::vector<slam::RobotTrajectory> odometry;
  std::vector<slam::RobotTrajectory> estimates;
  std::vector<ClosureReport> closures;
  TruthScores scores;
  slam::PipelineStats stats;
  slam::OptimizerSummary optimizer;
  size_t nodes = 0;
  // Separate frames among the robots: robots no loop closure links stay in their own frame.
  size_t frames = 0;
  EvaluationTimings timings;
  MirrorSetup mirror;    // Whether opposite-direction passes were matched, and if not why.
  ThetaSChoice theta_s;  // The threshold the run used.
  ClosureGuardReport guard;
  OutlierReport outliers;
  StartPriors start;  // --start-pose: the robots' priors, which fix the estimate's frame.
  // The pipeline's pose graph at the solution (every edge it built, dropped closures included;
  // injected outliers not), for `evaluate --write-graph`.
  std::shared_ptr<const slam::PoseGraph> graph;
};

struct EvaluateProgress {
  FeedProgress feed;
  std::function<void(const slam::OptimizerProgress&)> optimizer;
};

// `tagfleet evaluate`: detection over the dataset, optimisation, and (with ground truth) scores.
// With `injection` enabled, wrong loop closures are added to the graph before the solve (it
// needs ground truth); they are reported in `outliers`, not among `closures`.
[[nodiscard]] StatusOr<EvaluationResult> Evaluate(const io::Dataset& dataset,
                                                  const io::CalibrationSet& calibration,
                                                  const MethodConfig& config,
                                                  const EvaluateProgress& progress = {},
                                                  const OutlierInjectionOptions& injection = {},
                                                  const StartPriors& start_priors = {});

// Median, q-quantile (nearest rank, q in [0, 1]) and maximum of a sample (0 for an empty one).
double Median(std::vector<double> values);
double Quantile(std::vector<double> values, double q);
double Max(std::span<const double> values);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_EVALUATION_H_
