#include "io/start_pose.h"

#include <fmt/format.h>

#include <cmath>

#include "common/identifier.h"
#include "io/parse_error.h"
#include "io/value_ranges.h"

namespace tagfleet::io {

StatusOr<StartPose> ParseStartPose(std::string_view text) {
  const auto malformed = [&] {
    return InvalidArgumentError(
        fmt::format("start pose {}: expected ROBOT=X,Y,THETA", QuoteForMessage(text)));
  };
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos) return malformed();
  StartPose out;
  out.robot = std::string(text.substr(0, eq));
  if (!IsValidId(out.robot, IdKind::kRobot))
    return InvalidArgumentError(fmt::format("start pose {}: robot id {} is not valid",
                                            QuoteForMessage(text), QuoteForMessage(out.robot)));
  std::string_view rest = text.substr(eq + 1);
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const size_t comma = rest.find(',');
    // Exactly two commas: the last number runs to the end.
    if ((i < 2) != (comma != std::string_view::npos)) return malformed();
    const std::string part(rest.substr(0, comma));
    if (part.empty()) return malformed();
    size_t used = 0;
    try {
      v[i] = std::stod(part, &used);
    } catch (...) {
      used = 0;
    }
    if (used != part.size() || !std::isfinite(v[i]))
      return InvalidArgumentError(fmt::format("start pose {}: {} is not a finite number",
                                              QuoteForMessage(text), QuoteForMessage(part)));
    const std::string range_error =
        CheckValueRange(v[i], i < 2 ? ValueKind::kCoordinate : ValueKind::kAngle);
    if (!range_error.empty())
      return InvalidArgumentError(
          fmt::format("start pose {}: {}", QuoteForMessage(text), range_error));
    if (i < 2) rest = rest.substr(comma + 1);
  }
  out.pose = slam::Pose2(v[0], v[1], v[2]);
  return out;
}

std::string FormatStartPose(const StartPose& s) {
  return fmt::format("{}={},{},{}", s.robot, s.pose.x_m, s.pose.y_m, s.pose.theta_rad);
}

}  // namespace tagfleet::io
