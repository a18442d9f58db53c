#include <optional>
#include <system_error>
#include <unordered_map>

#include "io/antennas_csv.h"
#include "io/dataset.h"
#include "io/layout_csv.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/pose_csv.h"
#include "io/rfid_jsonl.h"
#include "io/robot_order.h"
#include "io/tag_changes_csv.h"
#include "io/tags_csv.h"
#include "io/text_file.h"

namespace tagfleet::io {
namespace {

struct Span {
  double begin_s;
  double end_s;
};

// The file's text, or nullopt if the optional file is absent.
StatusOr<std::optional<std::string>> ReadOptionalFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::optional<std::string>();
  TAGFLEET_ASSIGN_OR_RETURN(std::string text, ReadTextFile(path));
  return std::optional<std::string>(std::move(text));
}

std::unordered_map<std::string, Span> OdometrySpans(const std::vector<slam::StampedPose>& odo) {
  std::unordered_map<std::string, Span> spans;
  for (const auto& p : odo) {
    auto [it, first] = spans.try_emplace(p.robot, Span{p.stamp_s, p.stamp_s});
    if (!first) it->second.end_s = p.stamp_s;  // Sorted by stamp per robot.
  }
  return spans;
}

// Every inquiry needs odometry around it, since its pose is interpolated from odometry.
Status CheckInquiriesAgainstOdometry(const RfidLog& log, const std::string& file,
                                     const std::unordered_map<std::string, Span>& spans) {
  for (size_t i = 0; i < log.inquiries.size(); ++i) {
    const slam::Inquiry& q = log.inquiries[i];
    const auto span = spans.find(q.robot);
    if (span == spans.end()) {
      return FieldError(file, log.lines[i], "robot",
                        "robot \"" + q.robot + "\" has no odometry in " + kOdometryFile);
    }
    if (q.stamp_s < span->second.begin_s || q.stamp_s > span->second.end_s) {
      return FieldError(file, log.lines[i], "t",
                        FormatDouble(q.stamp_s) + " is outside the odometry of robot \"" + q.robot +
                            "\" (t from " + FormatDouble(span->second.begin_s) + " to " +
                            FormatDouble(span->second.end_s) + " in " + kOdometryFile + ")");
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Dataset> ReadDataset(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) {
    return NotFoundError("dataset folder " + dir.string() + " does not exist");
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    return InvalidArgumentError(dir.string() + " is not a dataset folder (not a directory)");
  }
  Dataset d;

  const std::string odometry_file = (dir / kOdometryFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::string odometry_text, ReadTextFile(odometry_file));
  TAGFLEET_ASSIGN_OR_RETURN(d.odometry, ParsePoseCsv(odometry_text, odometry_file));
  const std::vector<std::string> robots = RobotsInOrder(d.odometry);
  const auto spans = OdometrySpans(d.odometry);

  // tags.csv first, so that tag index i is tag_truth[i] for every listed tag.
  const std::string tags_file = (dir / kTagsFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::optional<std::string> tags_text, ReadOptionalFile(tags_file));
  if (tags_text.has_value()) {
    TAGFLEET_ASSIGN_OR_RETURN(d.tag_truth, ParseTagsCsv(*tags_text, tags_file, d.tags));
  }
  // Then the changes, so that appeared tags follow the tags present at the start.
  const std::string changes_file = (dir / kTagChangesFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::optional<std::string> changes_text,
                            ReadOptionalFile(changes_file));
  if (changes_text.has_value()) {
    TAGFLEET_ASSIGN_OR_RETURN(d.tag_changes,
                              ParseTagChangesCsv(*changes_text, changes_file, d.tag_truth, d.tags));
  }

  const std::string rfid_file = (dir / kRfidFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::string rfid_text, ReadTextFile(rfid_file));
  TAGFLEET_ASSIGN_OR_RETURN(RfidLog log, ParseRfidJsonl(rfid_text, rfid_file, d.tags));
  TAGFLEET_RETURN_IF_ERROR(CheckInquiriesAgainstOdometry(log, rfid_file, spans));
  d.antenna_names = std::move(log.antenna_names);
  d.inquiries = std::move(log.inquiries);
  SortByRobotThenStamp(d.inquiries, robots);

  const std::string truth_file = (dir / kGroundTruthFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::optional<std::string> truth_text, ReadOptionalFile(truth_file));
  if (truth_text.has_value()) {
    std::vector<int> lines;
    TAGFLEET_ASSIGN_OR_RETURN(std::vector<slam::StampedPose> truth,
                              ParsePoseCsv(*truth_text, truth_file, &lines));
    for (size_t i = 0; i < truth.size(); ++i) {
      const std::string& robot = truth[i].robot;
      if (!spans.contains(robot)) {
        return FieldError(truth_file, lines[i], "robot",
                          "robot \"" + robot + "\" has no odometry in " + kOdometryFile);
      }
    }
    d.ground_truth = std::move(truth);
    SortByRobotThenStamp(d.ground_truth, robots);
  }

  const std::string layout_file = (dir / kLayoutFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(std::optional<std::string> layout_text, ReadOptionalFile(layout_file));
  if (layout_text.has_value()) {
    TAGFLEET_ASSIGN_OR_RETURN(d.layout, ParseLayoutCsv(*layout_text, layout_file));
  }

  const std::string antennas_file = (dir / kAntennasFile).string();
  TAGFLEET_ASSIGN_OR_RETURN(const std::optional<std::string> antennas_text,
                            ReadOptionalFile(antennas_file));
  if (antennas_text.has_value()) {
    TAGFLEET_ASSIGN_OR_RETURN(auto mounts, ParseAntennasCsv(*antennas_text, antennas_file));
    TAGFLEET_ASSIGN_OR_RETURN(
        d.antenna_mounts, MatchAntennaMounts(std::move(mounts), d.antenna_names, antennas_file));
  }
  return d;
}

}  // namespace tagfleet::io
