#ifndef TAGFLEET_SERVICES_MAPPER_TESTING_STREAMING_FLEET_H_
#define TAGFLEET_SERVICES_MAPPER_TESTING_STREAMING_FLEET_H_

#include <cstdint>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "services/mapper/ingest.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_dictionary.h"

// A long synthetic fleet generated on the fly, for the mapper benchmark's long runs: the messages
// of hours of a large fleet in global publish order, holding O(robots + tags) state (the site's
// tags, one cursor per robot), never the messages.
//
// The site: a row of `aisles` parallel aisles (along y, `aisle_length_m` long, `aisle_pitch_m`
// apart), each lined with tags on both sides (shelves `shelf_offset_m` either side of the driving
// line), joined by a cross aisle at either end whose outer wall is lined with tags too. Robots
// drive laps: along the bottom cross aisle to an aisle a, up a, along the top cross aisle to a
// nearby aisle b, down b; b left or right of a, so every aisle is driven both ways. Only
// `initial_aisles` are open at the start; the others open one by one, evenly over the first
// `explore_seconds`, and while that lasts a share of the laps go up the newest open aisle (the
// covered area grows); afterwards every lap revisits the explored site. Tags move: each hour a
// share `moving_tag_share_per_h` of the tags (a Poisson process over all tags) relocate to a
// random shelf position, and reads follow a tag's current position. Reads as SyntheticFleet's:
// within 2.5 m, Poisson counts that fall off with distance, the left antenna sees the tags left
// of the robot, the right antenna those right of it. Odometry drifts as SyntheticFleet's.
// Deterministic for a seed.
namespace tagfleet::mapper::testing {

struct StreamingFleetOptions {
  int robots = 100;
  double inquiry_hz = 10.0;  // One odometry sample and one inquiry per step.
  double duration_s = 60.0;
  int aisles = 80;
  int initial_aisles = 6;
  double aisle_length_m = 30.0;
  double aisle_pitch_m = 4.0;         // Between driving lines of neighbouring aisles.
  double cross_aisle_offset_m = 2.0;  // Cross aisles' driving lines this far beyond the aisles.
  double tag_spacing_m = 0.4;
  double shelf_offset_m = 1.0;
  double speed_mps = 1.0;
  double explore_seconds = 3600.0;
  double frontier_lap_share = 0.25;  // While exploring: laps that go up the newest open aisle.
  double moving_tag_share_per_h = 0.02;
  double odometry_scale_noise = 0.01;
  double odometry_heading_drift_rad_per_m = 0.004;
  uint64_t seed = 1;
};

class StreamingFleet {
 public:
  explicit StreamingFleet(const StreamingFleetOptions& options);

  // Every robot's messages in the order a live fleet delivers them: by stamp, odometry before
  // the inquiry of the same stamp (robots in index order at equal stamps), seq from 1 per robot.
  // Inquiry tag indices are those of tags(). nullopt at the end.
  std::optional<RobotMessage> Next();

  const slam::TagDictionary& tags() const { return tags_; }
  const std::vector<std::string>& antennas() const { return antennas_; }
  const std::vector<std::string>& robot_names() const { return names_; }
  const std::vector<slam::Pose2>& start_poses() const { return start_poses_; }  // Map frame.
  size_t steps_per_robot() const { return steps_; }
  size_t total_inquiries() const { return steps_ * names_.size(); }
  size_t total_messages() const { return 2 * total_inquiries(); }

  // So far (at the stamp of the last message returned).
  size_t emitted() const { return emitted_; }
  uint64_t tag_moves() const { return tag_moves_; }
  int open_aisles() const { return open_aisles_; }
  // Aisles some robot has driven up or down so far.
  int visited_aisles() const;
  // A tag's current position (map frame).
  double tag_x(slam::TagIndex tag) const { return tag_pos_[tag].x; }
  double tag_y(slam::TagIndex tag) const { return tag_pos_[tag].y; }
  // The robot's true pose at its last odometry sample.
  const slam::Pose2& truth(size_t robot) const { return robots_[robot].truth; }

 private:
  struct Point {
    double x = 0, y = 0;
  };
  struct Robot {
    std::mt19937_64 rng;
    std::vector<Point> lap;  // Waypoints of the current lap; the robot is on segment `segment`.
    size_t segment = 0;
    double along_m = 0;  // On that segment.
    int aisle = 0;       // The aisle whose bottom end the current lap ends at.
    size_t step = 0;     // Of the next inquiry.
    uint64_t seq = 0;
    slam::Pose2 truth, odom;
  };
  struct Event {
    double stamp;
    bool inquiry;
    uint32_t robot;
    bool operator>(const Event& o) const {
      if (stamp != o.stamp) return stamp > o.stamp;
      if (inquiry != o.inquiry) return inquiry;
      return robot > o.robot;
    }
  };

  double AisleX(int aisle) const { return aisle * o_.aisle_pitch_m; }
  double BottomY() const { return -o_.cross_aisle_offset_m; }
  double TopY() const { return o_.aisle_length_m + o_.cross_aisle_offset_m; }
  void AddTag(double x, double y);
  size_t CellOf(double x, double y) const;
  void PlaceInCell(uint32_t tag);
  void RemoveFromCell(uint32_t tag);
  void MoveTagsUntil(double stamp_s);
  void UpdateOpenAisles(double t_s);
  void NewLap(Robot& r);
  slam::Pose2 PoseOnLap(const Robot& r) const;
  void Advance(Robot& r, double distance_m);
  RobotMessage Odometry(uint32_t index);
  RobotMessage Inquiry(uint32_t index);

  StreamingFleetOptions o_;
  std::vector<std::string> antennas_ = {"left", "right"};
  std::vector<std::string> names_;
  std::vector<slam::Pose2> start_poses_;
  slam::TagDictionary tags_;
  std::vector<Point> tag_pos_;
  // Tags by 1 m cell of the site (dense grid over the site's bounding box).
  double grid_x0_ = 0, grid_y0_ = 0;
  size_t grid_w_ = 0, grid_h_ = 0;
  std::vector<std::vector<uint32_t>> cells_;
  std::vector<Robot> robots_;
  std::vector<uint8_t> visited_;  // Per aisle.
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  size_t steps_ = 0;
  double dt_ = 0.1;
  int open_aisles_ = 0;
  std::mt19937_64 move_rng_;
  double next_move_s_ = 0;
  uint64_t tag_moves_ = 0;
  size_t emitted_ = 0;
};

}  // namespace tagfleet::mapper::testing

#endif  // TAGFLEET_SERVICES_MAPPER_TESTING_STREAMING_FLEET_H_
