#ifndef TAGFLEET_METHOD_METHOD_PIPELINE_H_
#define TAGFLEET_METHOD_METHOD_PIPELINE_H_

#include <memory>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "method/method_config.h"
#include "method/opposite_direction.h"
#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::method {

// A pipeline as a method configuration runs it, with what was decided on the way.
struct MethodPipeline {
  std::unique_ptr<slam::MappingPipeline> pipeline;
  ThetaSChoice theta_s;
  MirrorSetup mirror;
};

// The one place where `config` becomes a pipeline, for the offline commands and the mapper alike:
// the calibration's model, the threshold (fixed, or chosen from the training pairs of the
// heading hypotheses in use) and, for the extended method, opposite-direction matching
// (SetUpOppositeDirection; `mounts` may be empty).
[[nodiscard]] StatusOr<MethodPipeline> MakeMethodPipeline(
    const MethodConfig& config, const io::CalibrationSet& calibration,
    const std::vector<std::string>& antenna_names, const std::vector<io::AntennaMount>& mounts);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_METHOD_PIPELINE_H_
