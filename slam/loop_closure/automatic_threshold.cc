#include "slam/loop_closure/automatic_threshold.h"

#include <cmath>
#include <string>

namespace tagfleet::slam {

Status AutomaticThresholdOptions::Validate() const {
  if (!(min_heading_precision > 0.0 && min_heading_precision <= 1.0))
    return InvalidArgumentError("heading precision bound must lie in (0, 1], got " +
                                std::to_string(min_heading_precision));
  return Status::Ok();
}

StatusOr<AutomaticThreshold> ChooseThreshold(const SimilarityCalibration& calibration,
                                             const AutomaticThresholdOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  const std::vector<CalibrationBin>& bins = calibration.bins();
  int64_t total = 0, agreeing = 0;
  for (const CalibrationBin& b : bins) {
    total += b.count;
    agreeing += b.heading_agrees;
  }
  if (total > 0 && agreeing == 0)
    return FailedPreconditionError(
        "the calibration records no heading statistics (calibration file format 1): recalibrate "
        "with `tagfleet calibrate`, or give a fixed theta_S");
  // Suffix sums, from the top bin down: the pairs a threshold at each bin's edge would accept.
  int64_t above = 0, above_agreeing = 0;
  std::optional<AutomaticThreshold> best;
  for (auto it = bins.rbegin(); it != bins.rend(); ++it) {
    above += it->count;
    above_agreeing += it->heading_agrees;
    if (!it->usable || above == 0) continue;
    const double precision = static_cast<double>(above_agreeing) / static_cast<double>(above);
    if (precision >= options.min_heading_precision)
      best = AutomaticThreshold{it->lo, precision, above};
  }
  if (!best)
    return NotFoundError(
        "no similarity threshold gives a heading precision of " +
        std::to_string(static_cast<int>(std::lround(100.0 * options.min_heading_precision))) +
        "% on the training pairs: the training drive cannot tell this site's places apart by "
        "direction; give a fixed theta_S");
  return *best;
}

}  // namespace tagfleet::slam
