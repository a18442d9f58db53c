#ifndef TAGFLEET_METHOD_METHOD_CONFIG_H_
#define TAGFLEET_METHOD_METHOD_CONFIG_H_

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"
#include "slam/pipeline/mapping_pipeline.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::method {

// kPaper: the method as published (its measures, a fixed theta_S, least squares, no closure
// rejection, no opposite-direction matching), kept so that the paper's experiment stays
// reproducible. kExtended: this project's additions on top (docs/method.md).
enum class MethodVariant { kExtended, kPaper };
std::string MethodVariantName(MethodVariant v);
std::optional<MethodVariant> ParseMethodVariant(std::string_view name);

// The fixed threshold `--method paper` uses unless told otherwise: the sweep's recommendation
// before the automatic choice existed (docs/results.md).
inline constexpr double kPaperThetaS = 0.2;

// Which loop closures the final solve keeps (docs/method.md, "Closure selection"). kNone keeps
// every closure (the robust loss only down-weights); kGuard drops those whose χ² exceeds the
// bound after the solve and re-solves (slam::SolveWithClosureGuard); kGnc runs graduated
// non-convexity with a truncated-least-squares loss on the closures (slam::SolveWithGncTls);
// kPcm keeps the largest pairwise-consistent set of closures
// (slam::SelectPairwiseConsistentClosures), then runs the guard on what it kept; kSequential
// runs the guard batch by batch in the order the closures arrived
// (slam::SolveWithSequentialClosureGuard).
enum class ClosureSelection { kNone, kGuard, kGnc, kPcm, kSequential };
inline constexpr ClosureSelection kAllClosureSelections[] = {
    ClosureSelection::kNone, ClosureSelection::kGuard, ClosureSelection::kGnc,
    ClosureSelection::kPcm, ClosureSelection::kSequential};
const char* ClosureSelectionName(ClosureSelection selection);
std::optional<ClosureSelection> ParseClosureSelection(std::string_view name);
std::vector<std::string> ClosureSelectionNames();  // In kAllClosureSelections order.

// kFull: a graph node per inquiry (the paper's graph). kPlaces: a node per place, revisits add
// constraints to existing nodes (slam::PlaceReductionOptions, docs/lifelong.md).
enum class GraphKind { kFull, kPlaces };
std::string GraphKindName(GraphKind kind);
std::optional<GraphKind> ParseGraphKind(std::string_view name);

// The run-time choices of the method: what the paper varies (measure, ϑ_S, ϑ_D, the relaxation
// of motion constraints) and how the graph is solved. Everything else comes from the calibration.
// The defaults are the configuration the sweep recommends (docs/results.md: the lowest
// worst-scenario mean error of the extended sweep, supermarket 0.120 m, sparse 0.115 m, and
// within 0.03 m of that for every theta_S from 0.1 to 0.5); fields, flags and mapper.json keys:
// method_config_schema.h.
struct MethodConfig {
  MethodVariant variant = MethodVariant::kExtended;
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSingle;
  // A similarity in [0, 1]; nullopt: chosen per site from the calibration's training pairs
  // (ChooseThetaS).
  std::optional<double> theta_s;
  double theta_d_m = 1.0;
  // Multiplies every odometry covariance (Sect. V-B: "we relaxed motion constraints by
  // increasing their covariances").
  double relaxation = 4.0;
  // Same-robot fingerprints closer than this along the path are no candidates; calibration
  // must have used the same value.
  double exclusion_m = 10.0;
  // Beyond the paper: a robust loss on loop closures (none = the paper's least squares); scale
  // in standard deviations.
  slam::RobustLoss loop_closure_loss{slam::LossKind::kCauchy, 1.0};
  // Initial guess for the solver; as-given is the pipeline's odometry chain (the paper's TORO
  // also starts from odometry).
  slam::InitMethod init = slam::InitMethod::kAsGiven;
  int max_iterations = 100;
  // Beyond the paper: reject loop closures inconsistent with the rest of the graph under their
  // calibrated covariance. Not a stored mapper setting.
  ClosureSelection closure_selection = ClosureSelection::kGuard;
  GraphKind graph = GraphKind::kFull;

  [[nodiscard]] Status Validate() const;
  // "term, theta_S 0.5, theta_D 1 m, relaxation 4" plus any non-paper option.
  std::string Describe() const;
};

// The closure selection a run of `config` uses: none for the paper's method, whatever
// closure_selection says (it is not stored with a mapper's configuration), else closure_selection.
ClosureSelection EffectiveClosureSelection(const MethodConfig& config);

// What `--method paper` implies for the fields not given on the command line (`given`: schema
// keys, to which the keys set here are added): least squares and theta_S kPaperThetaS (its
// closure selection is EffectiveClosureSelection's). Validate then refuses a paper run with a
// robust loss or an automatic threshold.
void ApplyVariantDefaults(MethodConfig& config, std::set<std::string>& given);

// The threshold a run uses and where it came from.
struct ThetaSChoice {
  double theta_s = 0.0;
  bool automatic = false;
  // Automatic only: heading precision of the training pairs at or above theta_s, the lower of
  // the same-direction and (when matched) the mirrored model's.
  double heading_precision = 0.0;
  std::string Describe() const;  // "0.1 (automatic: heading precision 99.98 %)"
};

// Whether a run of `config` matches places passed the other way round: the extended method, with
// a calibration trained with an antenna mirror that holds mirrored bins for `model`.
bool MatchesOppositeDirections(const MethodConfig& config, const io::CalibrationSet& set,
                               const io::CalibrationModel& model);

// config.theta_s if fixed; otherwise slam::ChooseThreshold on the model's same-direction bins
// and, if opposite passes are matched, its mirrored bins: the higher of the two.
[[nodiscard]] StatusOr<ThetaSChoice> ChooseThetaS(const MethodConfig& config,
                                                  const io::CalibrationSet& set);

// The configuration the sweep recommends (docs/method.md, "Pipeline defaults"), i.e.
// MethodConfig{}: `tagfleet evaluate` and the mapper run it unless told otherwise.
MethodConfig RecommendedConfig();

// The calibrated model for the configuration's measure and ϑ_D; NotFound with a message naming
// what the file holds and how to calibrate the missing model.
[[nodiscard]] StatusOr<const io::CalibrationModel*> FindModel(const io::CalibrationSet& set,
                                                              const MethodConfig& config);

// Pipeline options for `config` at threshold `theta_s` (ChooseThetaS) with the calibration's
// combination density and motion noise.
slam::PipelineOptions PipelineOptionsFor(const MethodConfig& config, const io::CalibrationSet& set,
                                         double theta_s);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_METHOD_CONFIG_H_
