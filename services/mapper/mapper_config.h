#ifndef TAGFLEET_SERVICES_MAPPER_MAPPER_CONFIG_H_
#define TAGFLEET_SERVICES_MAPPER_MAPPER_CONFIG_H_

#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/start_pose.h"
#include "method/config_schema.h"
#include "method/method_config.h"
#include "method/start_priors.h"
#include "slam/core/pose2.h"
#include "slam/pipeline/mapping_pipeline.h"

// What determines the mapper's results, as recorded in DATA/mapper.json at the first start so that
// restarts and `tagfleet export` rebuild the same pipeline (docs/mapper.md, "Data directory").
namespace tagfleet::mapper {

using io::FormatStartPose;
using io::ParseStartPose;
using io::StartPose;

struct MapperConfig {
  // measure, ϑ_S, ϑ_D, relaxation, exclusion, loss, init, iterations: the same choices and the
  // same mapping onto PipelineOptions as `tagfleet evaluate` (method/method_config.h).
  method::MethodConfig method = method::RecommendedConfig();
  // The antennas inquiries may carry, in the order of the fingerprints' count lists.
  std::vector<std::string> antennas = {"left", "right"};
  std::vector<StartPose> start_poses;  // method/start_priors.h: what --start-pose means.
  double start_sigma_m = method::kDefaultStartSigmaM;
  double start_sigma_rad = method::kDefaultStartSigmaRad;

  method::StartPriors start_priors() const { return {start_poses, start_sigma_m, start_sigma_rad}; }

  [[nodiscard]] Status Validate() const;
  // One line: the method's description, antennas and start poses.
  std::string Describe() const;
};

// Every field of MapperConfig once: its mapper.json key, its tagfleet-mapper flag and how it
// reads and writes. JSON, differences, merging and flags derive from it.
const method::ConfigSchema<MapperConfig>& MapperConfigSchema();

// JSON of DATA/mapper.json (format version 1).
std::string MapperConfigToJson(const MapperConfig& config);
[[nodiscard]] StatusOr<MapperConfig> MapperConfigFromJson(std::string_view json,
                                                          const std::string& file_name);
// Human-readable differences ("theta_s: 0.5 (stored) vs 0.3 (given)"); empty if equal.
std::vector<std::string> ConfigDifferences(const MapperConfig& stored, const MapperConfig& given);
// `stored` with the fields whose keys are in `given` taken from `given_config` (the command line).
MapperConfig MergeGivenFields(const MapperConfig& stored, const MapperConfig& given_config,
                              const std::set<std::string>& given);

// The method pipeline for `config` with the calibration's model for its measure and ϑ_D (NotFound
// naming what the file holds otherwise), with every start pose set.
[[nodiscard]] StatusOr<std::unique_ptr<slam::MappingPipeline>> MakePipeline(
    const MapperConfig& config, const io::CalibrationSet& calibration);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_MAPPER_CONFIG_H_
