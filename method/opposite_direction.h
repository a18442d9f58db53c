#ifndef TAGFLEET_METHOD_OPPOSITE_DIRECTION_H_
#define TAGFLEET_METHOD_OPPOSITE_DIRECTION_H_

#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::method {

// How a run matches places passed the other way round (docs/method.md, "Opposite directions").
struct MirrorSetup {
  bool enabled = false;
  // Why it is off, for a warning; empty when enabled or when nothing was asked of it.
  std::string warning;
};

// Turns on opposite-direction matching in `pipeline` when the calibration was trained with an
// antenna mirror and holds mirrored bins for `model`. The run's antennas must be the ones the
// calibration was trained with (in order); `mounts` (the dataset's antennas.csv, may be empty)
// must then declare the same mirror. A calibration without a mirror is used as-is, with a
// warning: no mirrored closures are made.
[[nodiscard]] StatusOr<MirrorSetup> SetUpOppositeDirection(
    slam::MappingPipeline& pipeline, const io::CalibrationSet& calibration,
    const io::CalibrationModel& model, const std::vector<std::string>& antenna_names,
    const std::vector<io::AntennaMount>& mounts);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_OPPOSITE_DIRECTION_H_
