#include "method/method_pipeline.h"

namespace tagfleet::method {

StatusOr<MethodPipeline> MakeMethodPipeline(const MethodConfig& config,
                                            const io::CalibrationSet& calibration,
                                            const std::vector<std::string>& antenna_names,
                                            const std::vector<io::AntennaMount>& mounts) {
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  TAGFLEET_ASSIGN_OR_RETURN(const io::CalibrationModel* model, FindModel(calibration, config));
  MethodPipeline out;
  TAGFLEET_ASSIGN_OR_RETURN(out.theta_s, ChooseThetaS(config, calibration));
  TAGFLEET_ASSIGN_OR_RETURN(
      out.pipeline,
      slam::MappingPipeline::Create(PipelineOptionsFor(config, calibration, out.theta_s.theta_s),
                                    model->calibration, antenna_names.size()));
  if (config.variant == MethodVariant::kExtended) {
    TAGFLEET_ASSIGN_OR_RETURN(out.mirror, SetUpOppositeDirection(*out.pipeline, calibration, *model,
                                                                 antenna_names, mounts));
  }
  return out;
}

}  // namespace tagfleet::method
