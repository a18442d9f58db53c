#include "io/pose_csv.h"

#include <unordered_map>

#include "common/identifier.h"
#include "io/csv_reader.h"
#include "io/dataset_validation.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/robot_order.h"
#include "io/text_file.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kRobot, kT, kX, kY, kTheta };

struct IndexedRecord {
  std::string robot;
  double stamp_s;
  size_t index;
};

struct LastStamp {
  double stamp_s;
  int line;
};

}  // namespace

StatusOr<std::vector<slam::StampedPose>> ParsePoseCsv(std::string_view text,
                                                      const std::string& file_name,
                                                      std::vector<int>* lines) {
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader({"robot", "t", "x", "y", "theta"}));
  std::vector<slam::StampedPose> poses;
  std::vector<int> pose_lines;
  std::unordered_map<std::string, LastStamp> last;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(bool more, reader.NextRow());
    if (!more) break;
    slam::StampedPose pose;
    pose.robot = reader.Field(kRobot);
    if (!IsValidId(pose.robot, IdKind::kRobot)) {
      return reader.Error(
          kRobot, QuoteForMessage(pose.robot) + " is not a robot id ([A-Za-z0-9_.-]{1,64})");
    }
    double* targets[] = {&pose.stamp_s, &pose.pose.x_m, &pose.pose.y_m, &pose.pose.theta_rad};
    constexpr ValueKind kKinds[] = {ValueKind::kStamp, ValueKind::kCoordinate,
                                    ValueKind::kCoordinate, ValueKind::kAngle};
    for (size_t c = kT; c <= kTheta; ++c) {
      TAGFLEET_ASSIGN_OR_RETURN(*targets[c - kT], reader.RangedDouble(c, kKinds[c - kT]));
    }
    auto [it, first] = last.try_emplace(pose.robot, LastStamp{pose.stamp_s, reader.line()});
    if (!first) {
      if (pose.stamp_s <= it->second.stamp_s) {
        return reader.Error(
            kT, FormatDouble(pose.stamp_s) +
                    (pose.stamp_s == it->second.stamp_s ? " repeats" : " is before") +
                    " the previous stamp " + FormatDouble(it->second.stamp_s) + " of robot \"" +
                    pose.robot + "\" (line " + std::to_string(it->second.line) +
                    "); time must strictly increase per robot");
      }
      it->second = LastStamp{pose.stamp_s, reader.line()};
    }
    poses.push_back(std::move(pose));
    pose_lines.push_back(reader.line());
  }
  // Sorting indices keeps each pose paired with its line.
  std::vector<IndexedRecord> order(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) order[i] = {poses[i].robot, poses[i].stamp_s, i};
  SortByRobotThenStamp(order);
  std::vector<slam::StampedPose> sorted;
  sorted.reserve(poses.size());
  if (lines) lines->clear();
  for (const auto& o : order) {
    sorted.push_back(std::move(poses[o.index]));
    if (lines) lines->push_back(pose_lines[o.index]);
  }
  return sorted;
}

std::string FormatPoseCsv(const std::vector<slam::StampedPose>& poses) {
  std::string out = "robot,t,x,y,theta\n";
  out.reserve(out.size() + poses.size() * 48);
  for (const auto& p : poses) {
    out += p.robot;
    for (double v : {p.stamp_s, p.pose.x_m, p.pose.y_m, p.pose.theta_rad}) {
      out += ',';
      AppendDouble(out, v);
    }
    out += '\n';
  }
  return out;
}

StatusOr<std::vector<slam::StampedPose>> ReadPoseCsvFile(const std::filesystem::path& path) {
  TAGFLEET_ASSIGN_OR_RETURN(std::string text, ReadTextFile(path));
  return ParsePoseCsv(text, path.string());
}

Status WritePoseCsvFile(const std::filesystem::path& path, std::vector<slam::StampedPose> poses) {
  SortByRobotThenStamp(poses);
  TAGFLEET_RETURN_IF_ERROR(ValidateStampedPoses(poses, path.filename().string()));
  return WriteTextFileAtomically(path, FormatPoseCsv(poses));
}

}  // namespace tagfleet::io
