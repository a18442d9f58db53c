#include "io/dataset_validation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "common/identifier.h"
#include "io/antennas_csv.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/tag_truth_at.h"
#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

struct Span {
  double begin_s;
  double end_s;
};

std::string At(std::string_view file, const std::string& robot, double stamp_s) {
  return std::string(file) + ": robot \"" + robot + "\" at t " + FormatDouble(stamp_s) + ": ";
}

Status CheckRobotId(std::string_view file, const std::string& robot) {
  if (IsValidId(robot, IdKind::kRobot)) return Status::Ok();
  return InvalidArgumentError(std::string(file) + ": " + QuoteForMessage(robot) +
                              " is not a robot id ([A-Za-z0-9_.-]{1,64})");
}

// Each robot's stamps sorted, so that repeats are adjacent.
Status CheckDistinctStamps(std::string_view file,
                           std::unordered_map<std::string, std::vector<double>>& stamps) {
  for (auto& [robot, list] : stamps) {
    std::sort(list.begin(), list.end());
    const auto repeat = std::adjacent_find(list.begin(), list.end());
    if (repeat != list.end()) {
      return InvalidArgumentError(At(file, robot, *repeat) + "stamp appears twice");
    }
  }
  return Status::Ok();
}

std::unordered_map<std::string, Span> SpansOf(const std::vector<slam::StampedPose>& poses) {
  std::unordered_map<std::string, Span> spans;
  for (const auto& p : poses) {
    auto [it, first] = spans.try_emplace(p.robot, Span{p.stamp_s, p.stamp_s});
    if (!first) {
      it->second.begin_s = std::min(it->second.begin_s, p.stamp_s);
      it->second.end_s = std::max(it->second.end_s, p.stamp_s);
    }
  }
  return spans;
}

// The reader's range (value_ranges.h), so that nothing written fails to read back.
Status CheckRange(std::string_view prefix, std::string_view field, double value, ValueKind kind) {
  if (!std::isfinite(value)) {
    return InvalidArgumentError(std::string(prefix) + std::string(field) + " is not finite");
  }
  const std::string range_error = CheckValueRange(value, kind);
  if (range_error.empty()) return Status::Ok();
  return InvalidArgumentError(std::string(prefix) + std::string(field) + " " + range_error);
}

Status ValidateInquiries(const Dataset& d) {
  const auto spans = SpansOf(d.odometry);
  std::unordered_map<std::string, std::vector<double>> stamps;
  for (const auto& q : d.inquiries) {
    TAGFLEET_RETURN_IF_ERROR(CheckRobotId(kRfidFile, q.robot));
    const std::string where = At(kRfidFile, q.robot, q.stamp_s);
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "t", q.stamp_s, ValueKind::kStamp));
    stamps[q.robot].push_back(q.stamp_s);
    const auto span = spans.find(q.robot);
    if (span == spans.end()) return InvalidArgumentError(where + "robot has no odometry");
    if (q.stamp_s < span->second.begin_s || q.stamp_s > span->second.end_s) {
      return InvalidArgumentError(where + "outside the robot's odometry (t from " +
                                  FormatDouble(span->second.begin_s) + " to " +
                                  FormatDouble(span->second.end_s) + ")");
    }
    if (q.fingerprint.antennas.size() != d.antenna_names.size()) {
      return InvalidArgumentError(where + "fingerprint has " +
                                  std::to_string(q.fingerprint.antennas.size()) +
                                  " antenna lists but the dataset has " +
                                  std::to_string(d.antenna_names.size()) + " antennas");
    }
    for (const auto& antenna : q.fingerprint.antennas) {
      for (const auto& c : antenna) {
        if (c.tag >= d.tags.size()) {
          return InvalidArgumentError(where + "tag index " + std::to_string(c.tag) +
                                      " is not in the tag dictionary (size " +
                                      std::to_string(d.tags.size()) + ")");
        }
      }
    }
  }
  return CheckDistinctStamps(kRfidFile, stamps);
}

}  // namespace

Status ValidateStampedPoses(const std::vector<slam::StampedPose>& poses,
                            std::string_view file_name) {
  std::unordered_map<std::string, std::vector<double>> stamps;
  for (const auto& p : poses) {
    TAGFLEET_RETURN_IF_ERROR(CheckRobotId(file_name, p.robot));
    const std::string where = At(file_name, p.robot, p.stamp_s);
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "t", p.stamp_s, ValueKind::kStamp));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x", p.pose.x_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y", p.pose.y_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "theta", p.pose.theta_rad, ValueKind::kAngle));
    stamps[p.robot].push_back(p.stamp_s);
  }
  return CheckDistinctStamps(file_name, stamps);
}

Status ValidateDataset(const Dataset& d) {
  std::set<std::string> antennas;
  for (const auto& name : d.antenna_names) {
    if (!IsValidId(name, IdKind::kAntenna)) {
      return InvalidArgumentError(std::string(kRfidFile) + ": " + QuoteForMessage(name) +
                                  " is not an antenna name (" + IdRule(IdKind::kAntenna) +
                                  ", the wire's bound)");
    }
    if (!antennas.insert(name).second) {
      return InvalidArgumentError(std::string(kRfidFile) + ": antenna \"" + name +
                                  "\" listed twice");
    }
  }
  if (!d.inquiries.empty() && d.antenna_names.empty()) {
    return InvalidArgumentError(std::string(kRfidFile) + ": inquiries but no antenna names");
  }
  TAGFLEET_RETURN_IF_ERROR(ValidateStampedPoses(d.odometry, kOdometryFile));
  TAGFLEET_RETURN_IF_ERROR(ValidateStampedPoses(d.ground_truth, kGroundTruthFile));
  const auto odometry_spans = SpansOf(d.odometry);
  for (const auto& p : d.ground_truth) {
    if (!odometry_spans.contains(p.robot)) {
      return InvalidArgumentError(At(kGroundTruthFile, p.robot, p.stamp_s) +
                                  "robot has no odometry");
    }
  }
  TAGFLEET_RETURN_IF_ERROR(ValidateInquiries(d));
  std::unordered_set<slam::Epc, slam::EpcHash> epcs;
  for (const auto& t : d.tag_truth) {
    const std::string where = std::string(kTagsFile) + ": EPC " + t.epc.ToString() + ": ";
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x", t.x_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y", t.y_m, ValueKind::kCoordinate));
    if (!epcs.insert(t.epc).second) return InvalidArgumentError(where + "listed twice");
  }
  TagChangeChecker checker(d.tag_truth);
  for (size_t i = 0; i < d.tag_changes.size(); ++i) {
    const TagChangeTruth& c = d.tag_changes[i];
    const std::string where = std::string(kTagChangesFile) + ": change " + std::to_string(i) +
                              " (EPC " + c.epc.ToString() + "): ";
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "stamp_s", c.stamp_s, ValueKind::kStamp));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x_m", c.x_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y_m", c.y_m, ValueKind::kCoordinate));
    if (const auto problem = checker.Apply(c)) {
      return InvalidArgumentError(where + problem->field + ": " + problem->message);
    }
  }
  for (size_t i = 0; i < d.layout.size(); ++i) {
    const LayoutRect& r = d.layout[i];
    const std::string where = std::string(kLayoutFile) + ": rectangle " + std::to_string(i) + ": ";
    if (!IsValidId(r.kind, IdKind::kName)) {
      return InvalidArgumentError(where + QuoteForMessage(r.kind) +
                                  " is not a layout kind ([A-Za-z0-9_.-]{1,64})");
    }
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x0", r.x0_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y0", r.y0_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x1", r.x1_m, ValueKind::kCoordinate));
    TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y1", r.y1_m, ValueKind::kCoordinate));
  }
  if (!d.antenna_mounts.empty()) {
    TAGFLEET_ASSIGN_OR_RETURN(const auto sorted,
                              MatchAntennaMounts(d.antenna_mounts, d.antenna_names, kAntennasFile));
    if (sorted != d.antenna_mounts)
      return InvalidArgumentError(std::string(kAntennasFile) +
                                  ": mounts are not in the order of the antenna names");
    for (const AntennaMount& m : d.antenna_mounts) {
      const std::string where = std::string(kAntennasFile) + ": antenna " + m.antenna + ": ";
      TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "x", m.x_m, ValueKind::kCoordinate));
      TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "y", m.y_m, ValueKind::kCoordinate));
      TAGFLEET_RETURN_IF_ERROR(CheckRange(where, "yaw", m.yaw_rad, ValueKind::kAngle));
    }
  }
  return Status::Ok();
}

}  // namespace tagfleet::io
