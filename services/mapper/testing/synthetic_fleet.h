#ifndef TAGFLEET_SERVICES_MAPPER_TESTING_SYNTHETIC_FLEET_H_
#define TAGFLEET_SERVICES_MAPPER_TESTING_SYNTHETIC_FLEET_H_

#include <cstdint>
#include <string>
#include <vector>

#include "io/calibration_file.h"
#include "io/dataset.h"
#include "services/mapper/ingest.h"
#include "slam/core/odometry.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_dictionary.h"

// A small, fast, deterministic stand-in for a simulated warehouse, for the mapper's tests and
// benchmark: robots lap rectangular aisles lined with tags on both sides (left and right antenna
// see their own side), with drifting odometry. Robots sharing a loop revisit each other's places,
// so same-robot and cross-robot loop closures occur. Not a sensor model (see sim/ for that).
namespace tagfleet::mapper::testing {

struct SyntheticFleetOptions {
  int robots = 3;
  int loops = 1;  // Separate rectangular loops; robot i drives loop i % loops.
  double loop_width_m = 20.0;
  double loop_height_m = 10.0;
  double tag_spacing_m = 0.4;
  double shelf_offset_m = 1.0;  // Tags this far either side of the driving line.
  double speed_mps = 1.0;
  double inquiry_hz = 10.0;  // One odometry sample and one inquiry per step.
  double duration_s = 60.0;
  double odometry_scale_noise = 0.01;  // Per-step relative error of the distance.
  double odometry_heading_drift_rad_per_m = 0.004;
  uint64_t seed = 1;
};

struct SyntheticRobot {
  std::string name;
  // Publish order: at each step odometry, then the inquiry of the same stamp; seq from 1.
  // Inquiry tag indices are those of SyntheticFleet::tags.
  std::vector<RobotMessage> messages;
  std::vector<slam::StampedPose> truth;  // Map frame, at every step.
  slam::Pose2 start_pose;                // Map pose at the first odometry sample.
  size_t inquiries = 0;
};

struct SyntheticFleet {
  std::vector<std::string> antennas = {"left", "right"};
  slam::TagDictionary tags;
  std::vector<SyntheticRobot> robots;
  std::vector<io::TagTruth> tag_truth;  // Map frame.

  size_t inquiries() const;
  // The same data as a dataset folder would hold (for `tagfleet evaluate`'s code path).
  io::Dataset ToDataset() const;
  // Every robot's messages in the order a live fleet delivers them: by stamp, odometry first.
  std::vector<const RobotMessage*> GlobalOrder() const;
};

SyntheticFleet MakeSyntheticFleet(const SyntheticFleetOptions& options);

// A loop-closure model for S_seq (and S_single, S_term) at ϑ_D = 1 m: similarities from 0.5 up
// are usable, with a spread that shrinks as the similarity grows.
io::CalibrationSet SyntheticCalibration();

}  // namespace tagfleet::mapper::testing

#endif  // TAGFLEET_SERVICES_MAPPER_TESTING_SYNTHETIC_FLEET_H_
