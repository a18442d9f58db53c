#ifndef TAGFLEET_SLAM_LOOP_CLOSURE_AUTOMATIC_THRESHOLD_H_
#define TAGFLEET_SLAM_LOOP_CLOSURE_AUTOMATIC_THRESHOLD_H_

#include "common/status.h"
#include "slam/loop_closure/similarity_calibration.h"

namespace tagfleet::slam {

// Choosing theta_S from the training data, which the paper leaves open (Sect. VI). A loop
// closure asserts a relative heading (0, or pi for a mirrored match); the Gaussian of its bin
// describes the spread about it, but not a heading wrong by pi, which no covariance of the bin
// covers and which pulls the map apart. Of the training pairs at or above a threshold t, the
// share whose true relative heading agrees with the hypothesis (within pi/2) is the heading
// precision that threshold would give on a site like the training drive. The automatic threshold
// is the lowest bin edge at which it reaches the bound: every closure above it then carries
// place information, and lowering the threshold further only adds pairs of unrelated places.
struct AutomaticThresholdOptions {
  // 0.99: a wrong heading is a gross outlier; the robust loss and the closure guard absorb a
  // few, not a steady share. On the simulator's training drives the heading precision jumps from
  // 44-60 % in the lowest bin to over 99.9 % above it, so the choice does not hinge on this bound.
  double min_heading_precision = 0.99;

  [[nodiscard]] Status Validate() const;
};

struct AutomaticThreshold {
  double theta_s = 0.0;
  double heading_precision = 0.0;  // Of the training pairs at or above theta_s.
  int64_t pairs = 0;               // Training pairs at or above theta_s.
};

// The lowest edge t of a usable bin at which the heading precision of all pairs with similarity
// >= t meets the bound; FailedPrecondition if the calibration carries no heading statistics
// (written before they were recorded) and NotFound if no edge meets the bound.
[[nodiscard]] StatusOr<AutomaticThreshold> ChooseThreshold(
    const SimilarityCalibration& calibration, const AutomaticThresholdOptions& options = {});

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_LOOP_CLOSURE_AUTOMATIC_THRESHOLD_H_
