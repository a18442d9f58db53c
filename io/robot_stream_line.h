#ifndef TAGFLEET_IO_ROBOT_STREAM_LINE_H_
#define TAGFLEET_IO_ROBOT_STREAM_LINE_H_

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_dictionary.h"

// The line format of a live robot stream (docs/live-robots.md): one JSON object per line, the
// dataset's field names and units (docs/dataset-format.md), and a "type" that says which file
// the record would be a row of:
//   {"type":"odometry","t":12.5,"x":0.35,"y":0,"theta":0.012}
//   {"type":"inquiry","t":12.5,"reads":{"left":{"E20000000000000000000001":3},"right":{}}}
// "robot" is optional (it must name the agent's robot when given); unknown keys are ignored.
namespace tagfleet::io {

inline constexpr std::string_view kStreamTypeOdometry = "odometry";
inline constexpr std::string_view kStreamTypeInquiry = "inquiry";

struct StreamOdometry {
  double stamp_s = 0.0;
  slam::Pose2 pose;  // the robot's odom frame
};
struct StreamInquiry {
  double stamp_s = 0.0;
  // One count list per antenna of the stream's antenna_names; an antenna the line leaves out
  // detected nothing.
  slam::Fingerprint fingerprint;
};
using StreamRecord = std::variant<StreamOdometry, StreamInquiry>;

// Parses one line (without its line break). `antenna_names` (sorted) are the only antennas an
// inquiry may name; EPCs are interned into `tags`. Errors are kInvalidArgument with the field
// and the reason (`field "reads.top": unknown antenna (known: left, right)`); the caller adds
// where the line came from. Stamp order is the caller's to check.
[[nodiscard]] StatusOr<StreamRecord> ParseRobotStreamLine(
    std::string_view line, const std::string& robot, const std::vector<std::string>& antenna_names,
    slam::TagDictionary& tags);

// The lines the parser reads, with a trailing LF; numbers in their shortest exact form.
std::string FormatStreamOdometry(double stamp_s, const slam::Pose2& pose);
std::string FormatStreamInquiry(double stamp_s, const std::vector<std::string>& antenna_names,
                                const slam::Fingerprint& fingerprint,
                                const slam::TagDictionary& tags);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_ROBOT_STREAM_LINE_H_
