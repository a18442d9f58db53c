#include "io/tum_trajectory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include "common/identifier.h"
#include "io/number_format.h"
#include "io/text_file.h"

namespace tagfleet::io {
namespace {

constexpr double kUnitTolerance = 1e-6;
constexpr double kPlanarTolerance = 1e-9;

std::vector<std::string_view> SplitSpaces(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

}  // namespace

std::string FormatTum(const std::vector<slam::StampedPose>& poses) {
  std::string out = "# tagfleet trajectory";
  if (!poses.empty()) out += " of robot " + poses.front().robot;
  out += ", map frame: timestamp tx ty tz qx qy qz qw\n";
  for (const slam::StampedPose& p : poses) {
    const double half = 0.5 * p.pose.theta_rad;
    AppendDouble(out, p.stamp_s);
    out += ' ';
    AppendDouble(out, p.pose.x_m);
    out += ' ';
    AppendDouble(out, p.pose.y_m);
    out += " 0 0 0 ";
    AppendDouble(out, std::sin(half));
    out += ' ';
    AppendDouble(out, std::cos(half));
    out += '\n';
  }
  return out;
}

StatusOr<std::vector<slam::StampedPose>> ParseTum(std::string_view text,
                                                  const std::string& file_name,
                                                  const std::string& robot) {
  std::vector<slam::StampedPose> out;
  LineCursor cursor(text);
  while (cursor.NextContentLine()) {
    const std::string where = file_name + ":" + std::to_string(cursor.line_number()) + ": ";
    const std::vector<std::string_view> fields = SplitSpaces(cursor.line());
    if (fields.size() != 8)
      return InvalidArgumentError(where +
                                  "expected 8 numbers (timestamp tx ty tz qx qy qz qw), got " +
                                  std::to_string(fields.size()));
    double v[8];
    static constexpr const char* kNames[8] = {"timestamp", "tx", "ty", "tz",
                                              "qx",        "qy", "qz", "qw"};
    for (int i = 0; i < 8; ++i) {
      const ParsedDouble d = ParseFiniteDouble(fields[i]);
      if (d.error != NumberError::kNone)
        return InvalidArgumentError(where + kNames[i] + ": " +
                                    DescribeNumberError(d.error, fields[i]));
      v[i] = d.value;
    }
    const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(norm - 1.0) > kUnitTolerance)
      return InvalidArgumentError(where + "the quaternion is not of unit length");
    if (std::abs(v[3]) > kPlanarTolerance || std::abs(v[4]) > kPlanarTolerance ||
        std::abs(v[5]) > kPlanarTolerance)
      return InvalidArgumentError(where + "not a planar pose (tz, qx and qy must be 0)");
    if (!out.empty() && v[0] <= out.back().stamp_s)
      return InvalidArgumentError(where + "timestamp not above the previous line's");
    out.push_back({robot, v[0], {v[1], v[2], 2.0 * std::atan2(v[6], v[7])}});
    out.back().pose.theta_rad = std::remainder(out.back().pose.theta_rad, 2.0 * M_PI);
  }
  return out;
}

StatusOr<std::vector<std::filesystem::path>> WriteTumFiles(const std::filesystem::path& dir,
                                                           std::vector<slam::StampedPose> poses) {
  std::map<std::string, std::vector<slam::StampedPose>> by_robot;
  for (slam::StampedPose& p : poses) {
    if (!IsValidId(p.robot, IdKind::kRobot))
      return InvalidArgumentError("TUM export: '" + p.robot + "' is not a valid robot id");
    if (!std::isfinite(p.stamp_s) || !std::isfinite(p.pose.x_m) || !std::isfinite(p.pose.y_m) ||
        !std::isfinite(p.pose.theta_rad))
      return InvalidArgumentError("TUM export: a pose of robot " + p.robot + " is not finite");
    by_robot[p.robot].push_back(std::move(p));
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return UnavailableError("TUM export: cannot create " + dir.string() + ": " + ec.message());
  std::vector<std::filesystem::path> written;
  for (auto& [robot, list] : by_robot) {
    std::stable_sort(list.begin(), list.end(),
                     [](const auto& a, const auto& b) { return a.stamp_s < b.stamp_s; });
    for (size_t i = 1; i < list.size(); ++i)
      if (list[i].stamp_s <= list[i - 1].stamp_s)
        return InvalidArgumentError("TUM export: robot " + robot +
                                    " has two poses at t = " + FormatDouble(list[i].stamp_s));
    const std::filesystem::path path = dir / (robot + ".tum");
    TAGFLEET_RETURN_IF_ERROR(WriteTextFileAtomically(path, FormatTum(list)));
    written.push_back(path);
  }
  return written;
}

}  // namespace tagfleet::io
