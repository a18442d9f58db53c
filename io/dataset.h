#ifndef TAGFLEET_IO_DATASET_H_
#define TAGFLEET_IO_DATASET_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/epc.h"
#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"
#include "slam/core/tag_change.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::io {

// The files of a dataset folder (docs/dataset-format.md). odometry.csv and rfid.jsonl are
// required, the others optional.
inline constexpr char kOdometryFile[] = "odometry.csv";
inline constexpr char kRfidFile[] = "rfid.jsonl";
inline constexpr char kGroundTruthFile[] = "ground_truth.csv";
inline constexpr char kTagsFile[] = "tags.csv";
inline constexpr char kLayoutFile[] = "layout.csv";
inline constexpr char kAntennasFile[] = "antennas.csv";
inline constexpr char kTagChangesFile[] = "tag_changes.csv";

// A true tag position (tags.csv).
struct TagTruth {
  slam::Epc epc;
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const TagTruth&) const = default;
};

// A true change of the inventory (tag_changes.csv, optional): at stamp_s the tag moved to
// (x_m, y_m), appeared at (x_m, y_m), or went missing from (x_m, y_m), where it had been.
struct TagChangeTruth {
  double stamp_s = 0.0;
  slam::Epc epc;
  slam::TagChangeKind kind = slam::TagChangeKind::kMoved;
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const TagChangeTruth&) const = default;
};

// An axis-aligned obstacle of the environment (layout.csv, optional): racks and shelves that carry
// tags and block the path, walls. Used for pictures; the method never reads it.
struct LayoutRect {
  std::string kind;  // "rack", "shelf", "wall", ...
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
  bool operator==(const LayoutRect&) const = default;
};

// How one antenna (pair) is mounted (antennas.csv, optional): its position and boresight in the
// robot frame (x forward, y left) and the antenna that sees, on a pass the other way round, what
// this one sees (left <-> right; its own name for an antenna on the axis).
struct AntennaMount {
  std::string antenna;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  std::string mirror;
  bool operator==(const AntennaMount&) const = default;
};

// A dataset folder in memory (docs/dataset-format.md). One dataset may hold several robots.
struct Dataset {
  // Antenna names shared by every robot and inquiry, sorted; Fingerprint::antennas[i] belongs to
  // antenna_names[i].
  std::vector<std::string> antenna_names;
  // Every EPC of rfid.jsonl, tags.csv and tag_changes.csv. ReadDataset interns tags.csv first,
  // so tag index i is tag_truth[i] for every listed tag; EPCs that first occur in
  // tag_changes.csv (appeared tags) follow in file order, then EPCs seen only in rfid.jsonl.
  slam::TagDictionary tags;
  // Per robot sorted by stamp; robots in order of first appearance in odometry.csv.
  std::vector<slam::StampedPose> odometry;
  std::vector<slam::Inquiry> inquiries;
  std::vector<slam::StampedPose> ground_truth;  // Empty if ground_truth.csv is absent.
  // The tags present at time 0 (tags.csv); empty if tags.csv is absent.
  std::vector<TagTruth> tag_truth;
  // Every change after time 0 in time order (tag_changes.csv); empty if that file is absent.
  // TagTruthAt (io/tag_truth_at.h) gives the positions at any time.
  std::vector<TagChangeTruth> tag_changes;
  std::vector<LayoutRect> layout;  // Empty if layout.csv is absent.
  // One per antenna in antenna_names order; empty if antennas.csv is absent.
  std::vector<AntennaMount> antenna_mounts;

  // Robot ids in order of first appearance in odometry.
  std::vector<std::string> Robots() const;
  // The robot's odometry / ground truth as a trajectory (empty if none).
  slam::Trajectory OdometryOf(const std::string& robot) const;
  slam::Trajectory GroundTruthOf(const std::string& robot) const;
  // The robot's inquiries in stamp order.
  std::vector<const slam::Inquiry*> InquiriesOf(const std::string& robot) const;
  bool has_ground_truth() const { return !ground_truth.empty(); }
};

// Reads and validates a dataset folder. Errors name file, line and field
// ("<dir>/rfid.jsonl:17: field \"reads.left.<EPC>\": count -3 is negative"); a missing required
// file or folder is kNotFound, bad content kInvalidArgument.
[[nodiscard]] StatusOr<Dataset> ReadDataset(const std::filesystem::path& dir);
// Writes a dataset folder (created if missing); optional files only when non-empty (a stale one
// is removed). Rejects, before writing anything, data that ReadDataset would reject
// (ValidateDataset). Records are written per robot by stamp, numbers in shortest round-trip form,
// so ReadDataset gives back equal data (DatasetDifference is empty).
[[nodiscard]] Status WriteDataset(const Dataset& dataset, const std::filesystem::path& dir);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_DATASET_H_
