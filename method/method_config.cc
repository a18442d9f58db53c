#include "method/method_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "slam/loop_closure/automatic_threshold.h"

namespace tagfleet::method {

std::string MethodVariantName(MethodVariant v) {
  return v == MethodVariant::kPaper ? "paper" : "extended";
}

std::string GraphKindName(GraphKind kind) { return kind == GraphKind::kPlaces ? "places" : "full"; }

std::optional<GraphKind> ParseGraphKind(std::string_view name) {
  if (name == "places") return GraphKind::kPlaces;
  if (name == "full") return GraphKind::kFull;
  return std::nullopt;
}

std::optional<MethodVariant> ParseMethodVariant(std::string_view name) {
  if (name == "paper") return MethodVariant::kPaper;
  if (name == "extended") return MethodVariant::kExtended;
  return std::nullopt;
}

Status MethodConfig::Validate() const {
  if (theta_s && !(*theta_s >= 0.0 && *theta_s <= 1.0))
    return InvalidArgumentError(fmt::format("theta_S must lie in [0, 1], got {}", *theta_s));
  if (variant == MethodVariant::kPaper) {
    if (!theta_s)
      return InvalidArgumentError(
          "the paper's method uses a fixed theta_S: give a number, not auto, with --method paper");
    if (graph != GraphKind::kFull)
      return InvalidArgumentError(
          "the paper's method keeps a graph node per inquiry: --graph must be full with --method "
          "paper");
    if (loop_closure_loss.kind != slam::LossKind::kNone)
      return InvalidArgumentError(
          "the paper's method solves by least squares: the loop-closure loss must be none with "
          "--method paper");
  }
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
  for (const ClosureSelection s : kAllClosureSelections)
    if (name == ClosureSelectionName(s)) return s;
  return std::nullopt;
}

std::vector<std::string> ClosureSelectionNames() {
  std::vector<std::string> names;
  for (const ClosureSelection s : kAllClosureSelections) names.push_back(ClosureSelectionName(s));
  return names;
}

std::string MethodConfig::Describe() const {
  std::string s = fmt::format(
      "{}, theta_S {}, theta_D {} m, relaxation {}", slam::SimilarityMeasureName(measure),
      theta_s ? fmt::format("{}", *theta_s) : std::string("auto"), theta_d_m, relaxation);
  if (variant == MethodVariant::kPaper) s = "the paper's method: " + s;
  if (graph == GraphKind::kPlaces) s += ", a graph node per place";
  if (loop_closure_loss.kind != slam::LossKind::kNone)
    s += fmt::format(", {} loss {} on loop closures", slam::LossKindName(loop_closure_loss.kind),
                     loop_closure_loss.scale);
  if (init != slam::InitMethod::kAsGiven) s += fmt::format(", init {}", slam::InitMethodName(init));
  return s;
}

MethodConfig RecommendedConfig() { return MethodConfig{}; }

ClosureSelection EffectiveClosureSelection(const MethodConfig& config) {
  return config.variant == MethodVariant::kPaper ? ClosureSelection::kNone
                                                 : config.closure_selection;
}

void ApplyVariantDefaults(MethodConfig& config, std::set<std::string>& given) {
  if (config.variant != MethodVariant::kPaper) return;
  if (given.insert("loop_closure_loss").second)
    config.loop_closure_loss.kind = slam::LossKind::kNone;
  if (given.insert("theta_s").second && !config.theta_s) config.theta_s = kPaperThetaS;
}

std::string ThetaSChoice::Describe() const {
  if (!automatic) return fmt::format("{}", theta_s);
  return fmt::format("{} (automatic: heading precision {:.2f} % of the training pairs above it)",
                     theta_s, 100.0 * heading_precision);
}

bool MatchesOppositeDirections(const MethodConfig& config, const io::CalibrationSet& set,
                               const io::CalibrationModel& model) {
  return config.variant == MethodVariant::kExtended && !set.mirror_partner.empty() &&
         model.mirrored.has_value();
}

StatusOr<ThetaSChoice> ChooseThetaS(const MethodConfig& config, const io::CalibrationSet& set) {
  if (config.theta_s) return ThetaSChoice{*config.theta_s, false, 0.0};
  TAGFLEET_ASSIGN_OR_RETURN(const io::CalibrationModel* model, FindModel(set, config));
  const bool mirrored = MatchesOppositeDirections(config, set, *model);
  StatusOr<slam::AutomaticThreshold> same = slam::ChooseThreshold(model->calibration);
  if (!same.ok()) return same.status().WithContext("automatic theta_S");
  ThetaSChoice choice{same->theta_s, true, same->heading_precision};
  if (mirrored) {
    StatusOr<slam::AutomaticThreshold> m = slam::ChooseThreshold(*model->mirrored);
    if (!m.ok()) return m.status().WithContext("automatic theta_S of the mirrored pairs");
    choice.theta_s = std::max(choice.theta_s, m->theta_s);
    choice.heading_precision = std::min(choice.heading_precision, m->heading_precision);
  }
  return choice;
}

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

slam::PipelineOptions PipelineOptionsFor(const MethodConfig& config, const io::CalibrationSet& set,
                                         double theta_s) {
  slam::PipelineOptions o;
  o.measure = config.measure;
  o.theta_s = theta_s;
  o.combine.window_distance_m = config.theta_d_m;
  o.combine.min_inquiries_per_m = set.min_inquiries_per_m;
  o.exclusion_m = config.exclusion_m;
  o.motion = set.motion_noise;
  o.motion.relaxation = config.relaxation;
  o.optimizer.max_iterations = config.max_iterations;
  o.optimizer.loop_closure_loss = config.loop_closure_loss;
  o.reduction.enabled = config.graph == GraphKind::kPlaces;
  return o;
}

}  // namespace tagfleet::method
