#ifndef TAGFLEET_METHOD_START_PRIORS_H_
#define TAGFLEET_METHOD_START_PRIORS_H_

#include <map>
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/start_pose.h"
#include "slam/core/odometry.h"
#include "slam/pipeline/mapping_pipeline.h"

// `--start-pose ROBOT=X,Y,THETA` (repeatable) means the same everywhere: the robot's pose in the
// map frame at its first odometry sample, e.g. its dock (docs/mapper.md, "Map frame"). The mapper
// and `tagfleet evaluate` solve with it as a prior on the robot's first node; `tagfleet map-tags`,
// which takes a finished estimate, moves the estimate rigidly onto it.
namespace tagfleet::method {

inline constexpr double kDefaultStartSigmaM = 0.05;    // Prior's standard deviation, position.
inline constexpr double kDefaultStartSigmaRad = 0.02;  // ... and heading.

// The flags' help, for every command that takes them.
inline constexpr char kStartPoseHelp[] =
    "ROBOT=X,Y,THETA: the robot's map pose at its first odometry sample (e.g. its dock, in the "
    "site plan's frame); repeatable, one per robot";
inline constexpr char kStartSigmaMHelp[] = "Standard deviation of a start pose, position (m)";
inline constexpr char kStartSigmaRadHelp[] = "Standard deviation of a start pose, heading (rad)";

struct StartPriors {
  std::vector<io::StartPose> poses;
  double sigma_m = kDefaultStartSigmaM;
  double sigma_rad = kDefaultStartSigmaRad;

  // Each robot at most once; both standard deviations finite and > 0.
  [[nodiscard]] Status Validate() const;
};

// Parses every "ROBOT=X,Y,THETA" (io::ParseStartPose); InvalidArgument quoting the bad one.
[[nodiscard]] StatusOr<std::vector<io::StartPose>> ParseStartPoses(
    std::span<const std::string> texts);

// InvalidArgument "has no robot 'r9' (robots: r1, r2)" when a start pose names a robot outside
// `robots`.
[[nodiscard]] Status CheckStartPoseRobots(std::span<const io::StartPose> poses,
                                          std::span<const std::string> robots);

// A prior on each named robot's first node (slam::MappingPipeline::SetStartPose).
[[nodiscard]] Status SetStartPriors(const StartPriors& priors, slam::MappingPipeline& pipeline);

// Moves every trajectory (one shared frame) by one rigid motion onto the start poses: with one
// start pose its robot's first pose goes exactly to the start pose composed with the odometry up
// to that pose's stamp; with several, the motion is the least-squares fit of those positions
// (slam::AlignRigid2d). Returns the largest distance left between a robot's moved first pose and
// its start pose (0 with one). Fails if a named robot has no trajectory or no odometry.
[[nodiscard]] StatusOr<double> MoveToStartPoses(
    std::span<const io::StartPose> starts, const std::map<std::string, slam::Trajectory>& odometry,
    std::map<std::string, slam::Trajectory>& trajectories);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_START_PRIORS_H_
