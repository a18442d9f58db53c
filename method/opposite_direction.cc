#include "method/opposite_direction.h"

#include "io/antennas_csv.h"
#include "slam/similarity/antenna_mirror.h"

namespace tagfleet::method {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return "{" + out + "}";
}

}  // namespace

StatusOr<MirrorSetup> SetUpOppositeDirection(slam::MappingPipeline& pipeline,
                                             const io::CalibrationSet& calibration,
                                             const io::CalibrationModel& model,
                                             const std::vector<std::string>& antenna_names,
                                             const std::vector<io::AntennaMount>& mounts) {
  MirrorSetup setup;
  if (calibration.mirror_partner.empty() || !model.mirrored) {
    setup.warning =
        "the calibration has no mirrored-pair bins (calibrated without antennas.csv, or by an "
        "older tagfleet): places passed in the opposite direction are not matched; recalibrate "
        "on a training drive whose dataset has antennas.csv";
    return setup;
  }
  if (calibration.antennas != antenna_names)
    return InvalidArgumentError("the calibration was trained with antennas " +
                                Join(calibration.antennas) + ", this run has " +
                                Join(antenna_names));
  if (!mounts.empty()) {
    TAGFLEET_ASSIGN_OR_RETURN(const auto partner, io::MirrorPartners(mounts, antenna_names));
    if (partner != calibration.mirror_partner)
      return InvalidArgumentError(std::string("the dataset's ") + io::kAntennasFile +
                                  " pairs the antennas differently from the calibration's "
                                  "training data; recalibrate with this mounting");
  }
  TAGFLEET_ASSIGN_OR_RETURN(auto mirror, slam::AntennaMirror::Create(calibration.mirror_partner));
  TAGFLEET_RETURN_IF_ERROR(pipeline.EnableMirroredMatching(std::move(mirror), *model.mirrored));
  setup.enabled = true;
  return setup;
}

}  // namespace tagfleet::method
