#ifndef TAGFLEET_SERVICES_MAPPER_DATA_DIR_H_
#define TAGFLEET_SERVICES_MAPPER_DATA_DIR_H_

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "services/mapper/mapper_config.h"
#include "services/mapper/mapper_options.h"

// The mapper's data directory (docs/mapper.md, "Data directory"):
//   DATA/db/                 the fingerprint store (write-ahead log, snapshots)
//   DATA/mapper.json         the configuration of the first start (MapperConfig)
//   DATA/calibration.tfcal   a copy of the calibration of the first start
//   DATA/estimated.csv       written at shutdown and by `tagfleet export`
namespace tagfleet::mapper {

inline constexpr char kStoreSubdir[] = "db";
inline constexpr char kConfigFile[] = "mapper.json";
inline constexpr char kCalibrationCopy[] = "calibration.tfcal";
inline constexpr char kEstimatedFile[] = "estimated.csv";
inline constexpr char kTagsEstimatedFile[] = "tags_estimated.csv";

struct DataDirSetup {
  std::filesystem::path dir;
  MapperConfig config;
  io::CalibrationSet calibration;
  bool first_start = false;
  std::vector<std::string> notes;  // What was decided (forced changes), for the log.

  std::filesystem::path store_dir() const { return dir / kStoreSubdir; }
  std::filesystem::path estimated_csv() const { return dir / kEstimatedFile; }
};

// At a mapper start. First start (no mapper.json): needs options.calibration_path (else
// FailedPrecondition); copies it and records options.config. Later starts: the recorded
// configuration, with the fields in options.given taken from options.config; a difference from the
// record, or a --calibration whose content differs from the copy, fails with FailedPrecondition
// listing the differences unless options.force (then the record is rewritten). Either way the
// calibration must hold a model for the configuration's measure and ϑ_D.
[[nodiscard]] StatusOr<DataDirSetup> PrepareDataDir(const MapperOptions& options);

// For `tagfleet export`: the recorded configuration and calibration, nothing written.
[[nodiscard]] StatusOr<DataDirSetup> LoadDataDir(const std::filesystem::path& dir);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_DATA_DIR_H_
