#ifndef TAGFLEET_SLAM_TAGMAP_TAG_POSTERIOR_H_
#define TAGFLEET_SLAM_TAGMAP_TAG_POSTERIOR_H_

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "slam/core/pose2.h"
#include "slam/core/tag_state.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/site_plan.h"

namespace tagfleet::slam {

// One inquiry as evidence about one tag: where the robot was and how often each antenna saw the
// tag (0 = not detected, which is evidence too).
struct TagObservation {
  Pose2 pose;
  std::vector<uint32_t> counts;  // Per antenna.
  // The observation's share of one independent observation (see TagMapOptions::correlation_m):
  // its log-likelihood is multiplied by this.
  double weight = 1.0;
  // The trajectory's own uncertainty at this pose (map frame, isotropic): the variance of each
  // position coordinate and of the heading. 0 = the pose is taken as exact.
  double position_var_m2 = 0.0;
  double heading_var_rad2 = 0.0;
};

// How the posterior grid is summarised.
enum class TagSummary {
  kWholeGrid,  // Mean and covariance over the whole grid.
  kMainMode,   // Over the connected region around the most probable cell (cluster_floor).
  // The most probable cell as the position, and the second moment about it over the main mode's
  // region as the covariance (so the ellipse still holds the mode's spread and the offset of its
  // mean).
  kPeak,
  // The posterior's spatial (geometric) median over the whole grid, i.e. the point that minimises
  // the expected Euclidean distance to the tag, with the second moment about it as the
  // covariance. Unlike the mean it is not dragged by a long tail of the posterior (a ridge
  // running away from the path), and unlike the peak it does not jump to a narrow spike.
  kMedian,
};

struct TagPosteriorOptions {
  double cell_m = 0.2;
  // The posterior grid covers the detecting poses plus this margin (defaults to the model's reach).
  double margin_m = 0.0;
  // A mode is a connected set of cells above `mode_floor` of the peak holding at least
  // `min_mode_mass` of the posterior.
  double mode_floor = 0.05;
  double min_mode_mass = 0.1;
  // Every log-likelihood is divided by this (tempering, > 1 widens the posterior): the evidence
  // left correlated after the per-place weights, e.g. a tag's own mounting and orientation that
  // every inquiry of it shares.
  double temperature = 1.0;
  TagSummary summary = TagSummary::kMedian;
  // With kMainMode: the region is the 4-connected set of cells above this share of the peak that
  // holds the most probable cell.
  double cluster_floor = 1e-3;
  // Prior on how far a tag lies from the robots' path (the nearest pose among the tag's
  // observations): flat up to path_prior_m, a Gaussian fall-off of path_prior_sigma_m beyond.
  // Negative: the detection model's (DetectionModel::path_prior_m, learned from the training
  // set); 0 = no prior (uniform over the grid). Without it a tag seen from one side only, e.g.
  // on a wall shelf, has a posterior ridge reaching behind the shelf where no inquiry gives
  // negative evidence (docs/tag-mapping.md).
  double path_prior_m = -1.0;
  double path_prior_sigma_m = 0.5;
  // The prior never falls below this share of its flat part. The training drive passes every
  // tag closely, a working route need not: a tag in a part of the store off every route, read
  // only through reflections, must keep some prior where the non-detections put it. 0 = the
  // Gaussian fall-off all the way (down to e^-8, beyond 4 sigma). Negative: 0.2, or 0.5 with a
  // site plan (which rules out the aisles and so needs less of the path prior), both chosen on
  // supermarket seeds 11-20, not on the test seeds 1-10 (docs/tag-mapping.md).
  double path_prior_floor = -1.0;
  // The site's storage plan; null or empty: none. Cells within site_plan_margin_m (plus half a
  // cell, so a cell overlapping an area's edge counts as on it) of an area keep their
  // likelihood; beyond, a Gaussian fall-off of site_plan_sigma_m, down to site_plan_floor (a plan
  // that misses a shelf, or a frame a little off, must not rule a tag out). Off by default: it
  // needs a plan in the trajectories' frame (docs/tag-mapping.md, "Site plan").
  std::shared_ptr<const SitePlan> site_plan;
  double site_plan_margin_m = 0.1;
  double site_plan_sigma_m = 0.2;
  double site_plan_floor = 0.1;
  // A tag is `unplaced` (TagEstimate::unplaced) when its reads cannot place it: detected from
  // fewer than unplaced_min_places independent places (the sum of the detecting observations'
  // weights; one place gives a range, not a position), or with a 95 % radius (of the covariance
  // with the trajectory's share) beyond unplaced_radius_m, i.e. known no better than "somewhere
  // a reader could hear it". Negative radius: the detection model's reach (ReachM); 0 = never.
  double unplaced_min_places = 2.0;
  double unplaced_radius_m = -1.0;
  // A unimodal posterior's second moment is multiplied by this before the grid's resolution and
  // the trajectory's share are added (a multimodal one keeps its spread between the modes). The
  // per-place weights and the overdispersed counts make the grid posterior wider than the errors.
  // Negative: the detection model's (DetectionModel::covariance_scale, derived from the training
  // drive's own tags so that 95 % lie inside their 95 % ellipse, docs/tag-mapping.md), or
  // kDefaultCovarianceScale if the model has none. 1 = the raw second moment.
  double covariance_scale = -1.0;
};

// The covariance scale of a detection model that has none (trained without true tag positions to
// derive it from, or read from a calibration file written before the field): the value chosen by
// hand on supermarket seeds 11-20 before the scale was derived (docs/tag-mapping.md).
inline constexpr double kDefaultCovarianceScale = 0.5;

struct TagEstimate {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  Eigen::Vector2d map_point = Eigen::Vector2d::Zero();  // The most probable cell.
  int num_modes = 0;          // 1 = unimodal; more means the mean may sit between the modes.
  double peak_mass = 0.0;     // Posterior mass of the mode holding the map point.
  double summary_mass = 1.0;  // Posterior mass the mean and covariance were taken over.
  bool valid = false;         // False without any detection.
  // The trajectory's share of `covariance` (already added to it): the weighted mean over the
  // detecting observations of their position variance plus heading variance times the squared
  // distance to the tag (a heading error swings the tag about the pose).
  Eigen::Matrix2d trajectory_covariance = Eigen::Matrix2d::Zero();
  double places = 0.0;  // Independent places that detected it (sum of their weights).
  // Too weakly observed to place (TagPosteriorOptions::unplaced_min_places, unplaced_radius_m);
  // mean and covariance are still the best estimate.
  bool unplaced = false;
  // The unimodal posterior's second moment before TagPosteriorOptions::covariance_scale (zero for
  // a multimodal one, which the scale leaves alone): `covariance` is the resolved scale times
  // this plus the rest, which is what deriving the scale from known tags needs.
  Eigen::Matrix2d unscaled_spread = Eigen::Matrix2d::Zero();
};

// The state the mapping pass gives a tag: kUnplaced or kPresent (moved and missing need change
// detection against an earlier map, which the pass does not do).
inline TagState StateOf(const TagEstimate& estimate) {
  return estimate.unplaced ? TagState::kUnplaced : TagState::kPresent;
}

// The radius of the 95 % disc that holds the ellipse of `covariance`: sqrt(chi2_2(0.95)
// lambda_max).
double Radius95(const Eigen::Matrix2d& covariance);

// Whether options.site_plan is set and holds an area.
bool HasSitePlan(const TagPosteriorOptions& options);
// TagPosteriorOptions::path_prior_floor, resolved.
double PathPriorFloor(const TagPosteriorOptions& options);
// TagPosteriorOptions::covariance_scale, resolved against the model's.
double CovarianceScale(const TagPosteriorOptions& options, const DetectionModel& model);

// The grid posterior of a tag's position (uniform prior over the grid) given all observations
// (log-likelihoods weighted per observation and tempered), summarised by mean and covariance over
// the whole grid or its main mode, with its modes counted so that a bimodal case (e.g. a tag seen
// from both sides of a rack) is not hidden behind its mean.
TagEstimate EstimateTagPosition(std::span<const TagObservation> observations,
                                const DetectionModel& model, const TagPosteriorOptions& options);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_TAG_POSTERIOR_H_
