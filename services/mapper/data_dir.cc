#include "services/mapper/data_dir.h"

#include <fmt/format.h>

#include <system_error>

#include "io/text_file.h"

namespace tagfleet::mapper {
namespace {

namespace fs = std::filesystem;

StatusOr<io::CalibrationSet> ReadCalibration(const fs::path& path, const MapperConfig& config) {
  StatusOr<io::CalibrationSet> set = io::ReadCalibrationFile(path);
  if (!set.ok()) return set.status().WithContext("calibration " + path.string());
  StatusOr<const io::CalibrationModel*> model = method::FindModel(*set, config.method);
  if (!model.ok()) return model.status().WithContext("calibration " + path.string());
  return set;
}

}  // namespace

StatusOr<DataDirSetup> PrepareDataDir(const MapperOptions& options) {
  DataDirSetup setup;
  setup.dir = options.data_dir;
  std::error_code ec;
  fs::create_directories(setup.dir, ec);
  if (ec) return UnavailableError(fmt::format("creating {}: {}", setup.dir.string(), ec.message()));
  const fs::path json_path = setup.dir / kConfigFile;
  const fs::path calib_copy = setup.dir / kCalibrationCopy;

  if (!fs::exists(json_path)) {
    setup.first_start = true;
    if (options.calibration_path.empty())
      return FailedPreconditionError(
          fmt::format("{} is a new data directory: --calibration is required at the first start",
                      setup.dir.string()));
    StatusOr<std::string> bytes = io::ReadTextFile(options.calibration_path);
    if (!bytes.ok()) return bytes.status().WithContext("--calibration");
    TAGFLEET_ASSIGN_OR_RETURN(io::CalibrationSet set,
                              ReadCalibration(options.calibration_path, options.config));
    TAGFLEET_RETURN_IF_ERROR(io::WriteTextFileAtomically(calib_copy, *bytes));
    TAGFLEET_RETURN_IF_ERROR(
        io::WriteTextFileAtomically(json_path, MapperConfigToJson(options.config)));
    setup.config = options.config;
    setup.calibration = std::move(set);
    return setup;
  }

  TAGFLEET_ASSIGN_OR_RETURN(std::string json, io::ReadTextFile(json_path));
  TAGFLEET_ASSIGN_OR_RETURN(MapperConfig stored, MapperConfigFromJson(json, json_path.string()));
  const MapperConfig effective = MergeGivenFields(stored, options.config, options.given);
  std::vector<std::string> diffs = ConfigDifferences(stored, effective);

  bool replace_calibration = false;
  if (!options.calibration_path.empty()) {
    StatusOr<std::string> given = io::ReadTextFile(options.calibration_path);
    if (!given.ok()) return given.status().WithContext("--calibration");
    StatusOr<std::string> copy = io::ReadTextFile(calib_copy);
    if (!copy.ok()) return copy.status().WithContext("the data directory's calibration copy");
    if (*given != *copy) {
      diffs.push_back(fmt::format("calibration: {} differs from the copy in {}",
                                  options.calibration_path, calib_copy.string()));
      replace_calibration = true;
    }
  }
  if (!diffs.empty() && !options.force) {
    std::string message = fmt::format(
        "{} was started with a different configuration; restart with the recorded one (omit the "
        "options) or pass --force to change it:",
        setup.dir.string());
    for (const std::string& d : diffs) message += "\n  " + d;
    return FailedPreconditionError(message);
  }
  const fs::path calib_path = replace_calibration ? fs::path(options.calibration_path) : calib_copy;
  TAGFLEET_ASSIGN_OR_RETURN(io::CalibrationSet set, ReadCalibration(calib_path, effective));
  if (!diffs.empty()) {
    if (replace_calibration) {
      TAGFLEET_ASSIGN_OR_RETURN(std::string bytes, io::ReadTextFile(options.calibration_path));
      TAGFLEET_RETURN_IF_ERROR(io::WriteTextFileAtomically(calib_copy, bytes));
    }
    TAGFLEET_RETURN_IF_ERROR(io::WriteTextFileAtomically(json_path, MapperConfigToJson(effective)));
    for (const std::string& d : diffs) setup.notes.push_back("--force: changed " + d);
  }
  setup.config = effective;
  setup.calibration = std::move(set);
  return setup;
}

StatusOr<DataDirSetup> LoadDataDir(const fs::path& dir) {
  DataDirSetup setup;
  setup.dir = dir;
  const fs::path json_path = dir / kConfigFile;
  if (!fs::exists(json_path))
    return NotFoundError(
        fmt::format("{} is not a mapper data directory (no {}): start tagfleet-mapper on it first",
                    dir.string(), kConfigFile));
  TAGFLEET_ASSIGN_OR_RETURN(std::string json, io::ReadTextFile(json_path));
  TAGFLEET_ASSIGN_OR_RETURN(MapperConfig config, MapperConfigFromJson(json, json_path.string()));
  TAGFLEET_ASSIGN_OR_RETURN(io::CalibrationSet set,
                            ReadCalibration(dir / kCalibrationCopy, config));
  setup.config = std::move(config);
  setup.calibration = std::move(set);
  return setup;
}

}  // namespace tagfleet::mapper
