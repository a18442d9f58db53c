#include "slam/graph/optimizer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "slam/graph/edge_error.h"
#include "slam/graph/prior_pose_cost.h"
#include "slam/graph/relative_pose_cost.h"

namespace tagfleet::slam {
namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const RobustLoss& loss) {
  switch (loss.kind) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(loss.scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(loss.scale);
  }
  return nullptr;
}

class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const OptimizerProgress&)>& progress)
      : progress_(progress) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    progress_({s.iteration, 2.0 * s.cost, s.cumulative_time_in_seconds});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const OptimizerProgress&)>& progress_;
};

Status ValidateLoss(const RobustLoss& loss, const char* name) {
  if (loss.kind != LossKind::kNone && !(loss.scale > 0.0 && std::isfinite(loss.scale))) {
    return InvalidArgumentError(std::string(name) + " scale must be positive and finite");
  }
  return Status::Ok();
}

}  // namespace

const char* LossKindName(LossKind kind) {
  switch (kind) {
    case LossKind::kNone:
      return "none";
    case LossKind::kHuber:
      return "huber";
    case LossKind::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

std::optional<LossKind> ParseLossKind(std::string_view name) {
  for (const LossKind k : {LossKind::kNone, LossKind::kHuber, LossKind::kCauchy}) {
    if (name == LossKindName(k)) return k;
  }
  return std::nullopt;
}

Status OptimizerOptions::Validate() const {
  if (max_iterations < 0) return InvalidArgumentError("max_iterations must be >= 0");
  if (max_seconds && !(*max_seconds > 0.0)) {
    return InvalidArgumentError("max_seconds must be positive");
  }
  if (num_threads < 1) return InvalidArgumentError("num_threads must be >= 1");
  if (!(initial_trust_region_radius > 0.0)) {
    return InvalidArgumentError("initial_trust_region_radius must be positive");
  }
  if (!(function_tolerance > 0.0)) {
    return InvalidArgumentError("function_tolerance must be positive");
  }
  TAGFLEET_RETURN_IF_ERROR(ValidateLoss(loop_closure_loss, "loop_closure_loss"));
  return ValidateLoss(prior_loss, "prior_loss");
}

StatusOr<SolveResult> Solve(const PoseGraph& graph, const OptimizerOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  const auto start = std::chrono::steady_clock::now();
  SolveResult result;
  result.estimates = graph.Estimates();
  OptimizerSummary& summary = result.summary;
  summary.initial_chi2 = TotalChi2(graph, result.estimates);

  const size_t n = graph.num_nodes();
  std::vector<std::array<double, 3>> params(n);
  for (size_t i = 0; i < n; ++i) {
    const Pose2& p = result.estimates[i];
    params[i] = {p.x_m, p.y_m, p.theta_rad};
  }
  const std::unique_ptr<ceres::LossFunction> loop_loss = MakeLoss(options.loop_closure_loss);
  const std::unique_ptr<ceres::LossFunction> prior_loss = MakeLoss(options.prior_loss);

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const GraphEdge& edge : graph.edges()) {
    // Validated when the edge was added, so the factorisation exists.
    const Eigen::Matrix3d sqrt_info = *SqrtInformation(edge.information);
    if (edge.kind == EdgeKind::kPrior) {
      problem.AddResidualBlock(PriorPoseCost::Create(edge.measurement, sqrt_info), prior_loss.get(),
                               params[edge.from].data());
    } else {
      problem.AddResidualBlock(RelativePoseCost::Create(edge.measurement, sqrt_info),
                               edge.kind == EdgeKind::kLoopClosure ? loop_loss.get() : nullptr,
                               params[edge.from].data(), params[edge.to].data());
    }
  }
  // Gauge freedom: a component's χ² is invariant under a rigid motion of all its poses, so
  // without a prior one pose per component must be held fixed or the normal equations are
  // singular.
  for (const size_t anchor : graph.Anchors()) {
    if (!graph.EdgesOf(anchor).empty()) problem.SetParameterBlockConstant(params[anchor].data());
  }

  if (problem.NumResidualBlocks() == 0) {
    summary.final_chi2 = summary.initial_chi2;
    summary.usable = summary.converged = true;
    summary.message = "no edges: nothing to optimise";
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver_options.max_num_iterations = options.max_iterations;
  if (options.max_seconds) solver_options.max_solver_time_in_seconds = *options.max_seconds;
  solver_options.num_threads = options.num_threads;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.initial_trust_region_radius = options.initial_trust_region_radius;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ProgressCallback callback(options.progress);
  if (options.progress) solver_options.callbacks.push_back(&callback);

  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  summary.usable = ceres_summary.IsSolutionUsable();
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.message = ceres_summary.message;
  // Ceres records the start as iteration 0; count only the steps tried after it.
  summary.iterations = std::max<int>(0, static_cast<int>(ceres_summary.iterations.size()) - 1);
  summary.initial_robust_cost = 2.0 * ceres_summary.initial_cost;
  if (summary.usable) {
    for (size_t i = 0; i < n; ++i) {
      result.estimates[i] = Pose2(params[i][0], params[i][1], WrapAngle(params[i][2]));
    }
    summary.final_robust_cost = 2.0 * ceres_summary.final_cost;
    summary.final_chi2 = TotalChi2(graph, result.estimates);
  } else {
    summary.final_robust_cost = summary.initial_robust_cost;
    summary.final_chi2 = summary.initial_chi2;
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

StatusOr<OptimizerSummary> Optimize(PoseGraph& graph, const OptimizerOptions& options) {
  TAGFLEET_ASSIGN_OR_RETURN(SolveResult result, Solve(graph, options));
  if (result.summary.usable) graph.SetEstimates(result.estimates);
  return result.summary;
}

}  // namespace tagfleet::slam
