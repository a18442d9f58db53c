#include "method/method_config.h"

#include <fmt/format.h>

#include <cmath>

namespace tagfleet::method {

Status MethodConfig::Validate() const {
  if (!(theta_s >= 0.0 && theta_s <= 1.0))
    return InvalidArgumentError(fmt::format("theta_S must lie in [0, 1], got {}", theta_s));
  if (!(theta_d_m > 0.0) || !std::isfinite(theta_d_m))
    return InvalidArgumentError(fmt::format("theta_D must be > 0 m, got {}", theta_d_m));
  if (!(relaxation > 0.0) || !std::isfinite(relaxation))
    return InvalidArgumentError(fmt::format("relaxation must be > 0, got {}", relaxation));
  if (!(exclusion_m >= 0.0) || !std::isfinite(exclusion_m))
    return InvalidArgumentError(fmt::format("exclusion must be >= 0 m, got {}", exclusion_m));
  if (!(loop_closure_loss.scale > 0.0))
    return InvalidArgumentError("robust loss scale must be > 0");
  if (max_iterations < 0) return InvalidArgumentError("max iterations must be >= 0");
  return Status::Ok();
}

const char* ClosureSelectionName(ClosureSelection selection) {
  switch (selection) {
    case ClosureSelection::kNone:
      return "none";
    case ClosureSelection::kGuard:
      return "guard";
    case ClosureSelection::kGnc:
      return "gnc";
    case ClosureSelection::kPcm:
      return "pcm";
    case ClosureSelection::kSequential:
      return "sequential";
  }
  return "unknown";
}

std::optional<ClosureSelection> ParseClosureSelection(std::string_view name) {
  for (const ClosureSelection s :
       {ClosureSelection::kNone, ClosureSelection::kGuard, ClosureSelection::kGnc,
        ClosureSelection::kPcm, ClosureSelection::kSequential})
    if (name == ClosureSelectionName(s)) return s;
  return std::nullopt;
}

std::string MethodConfig::Describe() const {
  std::string s = fmt::format("{}, theta_S {}, theta_D {} m, relaxation {}",
                              slam::SimilarityMeasureName(measure), theta_s, theta_d_m, relaxation);
  if (loop_closure_loss.kind != slam::LossKind::kNone)
    s += fmt::format(", {} loss {} on loop closures", slam::LossKindName(loop_closure_loss.kind),
                     loop_closure_loss.scale);
  if (init != slam::InitMethod::kAsGiven) s += fmt::format(", init {}", slam::InitMethodName(init));
  return s;
}

MethodConfig RecommendedConfig() { return MethodConfig{}; }

StatusOr<const io::CalibrationModel*> FindModel(const io::CalibrationSet& set,
                                                const MethodConfig& config) {
  const io::CalibrationModel* model = set.Find(config.measure, config.theta_d_m);
  if (model == nullptr)
    return NotFoundError(fmt::format(
        "the calibration has no model for measure {} at theta_D {} m (it holds: {}); run "
        "`tagfleet calibrate --measure {} --theta-d {}` or calibrate without --measure",
        slam::SimilarityMeasureName(config.measure), config.theta_d_m, set.Describe(),
        slam::SimilarityMeasureName(config.measure), config.theta_d_m));
  return model;
}

slam::PipelineOptions PipelineOptionsFor(const MethodConfig& config,
                                         const io::CalibrationSet& set) {
  slam::PipelineOptions o;
  o.measure = config.measure;
  o.theta_s = config.theta_s;
  o.combine.window_distance_m = config.theta_d_m;
  o.combine.min_inquiries_per_m = set.min_inquiries_per_m;
  o.exclusion_m = config.exclusion_m;
  o.motion = set.motion_noise;
  o.motion.relaxation = config.relaxation;
  o.optimizer.max_iterations = config.max_iterations;
  o.optimizer.loop_closure_loss = config.loop_closure_loss;
  return o;
}

}  // namespace tagfleet::method
