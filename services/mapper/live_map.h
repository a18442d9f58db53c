#ifndef TAGFLEET_SERVICES_MAPPER_LIVE_MAP_H_
#define TAGFLEET_SERVICES_MAPPER_LIVE_MAP_H_

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/dataset.h"
#include "slam/pipeline/mapping_pipeline.h"
#include "transport/messages.h"

namespace tagfleet::mapper {

// Bounds of what the live map page is sent (docs/live-map.md, "Limits").
struct LiveMapOptions {
  size_t max_path_points = 300;     // Newest trajectory nodes per robot.
  size_t max_loop_closures = 2000;  // Newest loop closures.
};

// A tag's state class, by the major semi-axis of its 95 % ellipse: the page colours tags by it.
struct TagStateClass {
  std::string_view name;
  double max_semi_axis_m;  // Inclusive upper bound; the last class has none.
};
inline constexpr std::array<TagStateClass, 3> kTagStateClasses = {{
    {"tight", 0.5},
    {"medium", 1.5},
    {"loose", 1e300},
}};

// The 95 % confidence ellipse of a 2-D Gaussian: semi-axes and the major axis' direction.
struct Ellipse95 {
  double major_m = 0.0;
  double minor_m = 0.0;
  double angle_rad = 0.0;  // Of the major axis from +x.
};
Ellipse95 Ellipse95Of(double cov_xx_m2, double cov_xy_m2, double cov_yy_m2);
std::string_view TagStateOf(const Ellipse95& ellipse);

// One loop closure as a segment in the map frame between the two inquiries' poses.
struct LiveLoopClosure {
  std::string query_robot, match_robot;
  double x0_m = 0.0, y0_m = 0.0;  // Query.
  double x1_m = 0.0, y1_m = 0.0;  // Match.
  bool cross_robot() const { return query_robot != match_robot; }
};

// The newest `max` loop closures whose robots both have a trajectory in `trajectories`, placed
// at their stamps along those trajectories; `robots` names the records' robot ids.
std::vector<LiveLoopClosure> LoopClosureSegments(
    std::span<const slam::LoopClosureRecord> records, std::span<const std::string> robots,
    std::span<const transport::TrajectoryMsg> trajectories, size_t max);

// What GET /v1/live/tags answers (docs/live-map.md).
struct LiveTagsReply {
  bool unchanged = false;  // The client's version is current: nothing to send.
  std::shared_ptr<const std::string> body;
  std::string etag;
};

// The snapshot the live map page reads: written by the mapper's threads after each optimiser
// round (UpdateRobots with nodes, SetLoopClosures), after each batch of latest poses
// (UpdateRobots without nodes) and after each tag map round (UpdateTags); read by HTTP worker
// threads. Writers only replace small pieces under a short lock; readers serialise outside it
// and cache the JSON per version, so a page polling never holds up the mapper.
class LiveMap {
 public:
  explicit LiveMap(LiveMapOptions options = {});
  LiveMap(const LiveMap&) = delete;
  LiveMap& operator=(const LiveMap&) = delete;

  void SetLayout(std::vector<io::LayoutRect> layout);
  // A message with nodes replaces the robot's recent path; every message sets its current pose.
  void UpdateRobots(std::span<const transport::TrajectoryMsg> trajectories);
  void SetGraphVersion(uint64_t version);
  void SetLoopClosures(std::vector<LiveLoopClosure> closures, size_t total);
  // Entries that changed in one tag map round (new or moved tags).
  void UpdateTags(std::span<const transport::TagMapEntryMsg> changed);

  // JSON bodies (docs/live-map.md). `since_version` of a reply of this process: only the tags
  // changed after it (empty when unchanged); anything else: every tag.
  std::shared_ptr<const std::string> StateJson() const;
  LiveTagsReply Tags(std::optional<uint64_t> since_version, std::string_view epoch,
                     std::string_view if_none_match) const;
  std::shared_ptr<const std::string> LayoutJson() const;

  const LiveMapOptions& options() const { return options_; }
  // Random per process: a version of another process (a restarted mapper) is no base for a delta.
  const std::string& epoch() const { return epoch_; }
  uint64_t tags_version() const;
  size_t num_tags() const;

 private:
  struct Robot {
    double stamp_s = 0.0;
    slam::Pose2 pose;
    std::shared_ptr<const std::vector<double>> path_xy_m;  // x0,y0,x1,y1,...
  };
  struct Tag {
    transport::TagMapEntryMsg entry;
    uint64_t version = 0;  // tags_version_ of the update that last changed it.
  };

  const LiveMapOptions options_;
  const std::string epoch_;

  mutable std::mutex mu_;  // Guards everything below.
  std::shared_ptr<const std::vector<io::LayoutRect>> layout_;
  std::map<std::string, Robot> robots_;
  std::shared_ptr<const std::vector<LiveLoopClosure>> closures_;
  size_t closures_total_ = 0;
  uint64_t graph_version_ = 0;
  uint64_t state_version_ = 0;       // Bumped by every change of the state above.
  std::map<std::string, Tag> tags_;  // By EPC.
  uint64_t tags_version_ = 0;
  uint64_t map_version_ = 0;  // Graph version of the newest tag entry.
  // Serialised replies of the current versions, built by the first reader that needs them.
  mutable std::shared_ptr<const std::string> state_json_;
  mutable uint64_t state_json_version_ = UINT64_MAX;
  mutable std::shared_ptr<const std::string> tags_json_;
  mutable uint64_t tags_json_version_ = UINT64_MAX;
  mutable std::shared_ptr<const std::string> layout_json_;
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_LIVE_MAP_H_
