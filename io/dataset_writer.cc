#include <system_error>

#include "io/antennas_csv.h"
#include "io/dataset.h"
#include "io/dataset_validation.h"
#include "io/layout_csv.h"
#include "io/pose_csv.h"
#include "io/rfid_jsonl.h"
#include "io/robot_order.h"
#include "io/tag_changes_csv.h"
#include "io/tags_csv.h"
#include "io/text_file.h"

namespace tagfleet::io {
namespace {

// An optional file is written when there is content and removed otherwise, so that a stale file
// from an earlier dataset in the same folder is not read back.
Status WriteOrRemove(const std::filesystem::path& path, bool present, const std::string& text) {
  if (present) return WriteTextFileAtomically(path, text);
  std::error_code ec;
  std::filesystem::remove(path, ec);
  if (ec) return UnavailableError(path.string() + ": cannot remove stale file: " + ec.message());
  return Status::Ok();
}

}  // namespace

Status WriteDataset(const Dataset& dataset, const std::filesystem::path& dir) {
  TAGFLEET_RETURN_IF_ERROR(ValidateDataset(dataset).WithContext("dataset not written"));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return UnavailableError(dir.string() + ": cannot create folder: " + ec.message());

  std::vector<slam::StampedPose> odometry = dataset.odometry;
  const std::vector<std::string> robots = RobotsInOrder(odometry);
  SortByRobotThenStamp(odometry, robots);
  TAGFLEET_RETURN_IF_ERROR(WriteTextFileAtomically(dir / kOdometryFile, FormatPoseCsv(odometry)));

  std::vector<slam::Inquiry> inquiries = dataset.inquiries;
  SortByRobotThenStamp(inquiries, robots);
  TAGFLEET_RETURN_IF_ERROR(WriteTextFileAtomically(
      dir / kRfidFile, FormatRfidJsonl(dataset.antenna_names, inquiries, dataset.tags)));

  std::vector<slam::StampedPose> truth = dataset.ground_truth;
  SortByRobotThenStamp(truth, robots);
  TAGFLEET_RETURN_IF_ERROR(
      WriteOrRemove(dir / kGroundTruthFile, !truth.empty(), FormatPoseCsv(truth)));
  TAGFLEET_RETURN_IF_ERROR(
      WriteOrRemove(dir / kTagsFile, !dataset.tag_truth.empty(), FormatTagsCsv(dataset.tag_truth)));
  TAGFLEET_RETURN_IF_ERROR(WriteOrRemove(dir / kTagChangesFile, !dataset.tag_changes.empty(),
                                         FormatTagChangesCsv(dataset.tag_changes)));
  TAGFLEET_RETURN_IF_ERROR(
      WriteOrRemove(dir / kLayoutFile, !dataset.layout.empty(), FormatLayoutCsv(dataset.layout)));
  TAGFLEET_RETURN_IF_ERROR(WriteOrRemove(dir / kAntennasFile, !dataset.antenna_mounts.empty(),
                                         FormatAntennasCsv(dataset.antenna_mounts)));
  return Status::Ok();
}

}  // namespace tagfleet::io
