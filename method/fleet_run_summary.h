#ifndef TAGFLEET_METHOD_FLEET_RUN_SUMMARY_H_
#define TAGFLEET_METHOD_FLEET_RUN_SUMMARY_H_

#include <cstddef>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "slam/eval/trajectory_evaluation.h"

namespace tagfleet::method {

// One robot's ingestion check: the mapper's nodes against the dataset's inquiries.
struct IngestionCheck {
  std::string robot;
  size_t inquiries = 0;   // in the dataset
  size_t nodes = 0;       // in the mapper's estimate
  size_t missing = 0;     // inquiry stamps without a node
  size_t unexpected = 0;  // node stamps without an inquiry (duplicates included)
  bool exact() const { return missing == 0 && unexpected == 0 && nodes == inquiries; }
};

// The closing numbers of a fleet run: exactly-once ingestion, odometry vs estimate error.
struct FleetRunSummary {
  std::vector<IngestionCheck> ingestion;
  slam::FleetEvaluation odometry;  // odometry at the inquiry stamps, per robot / pooled
  slam::FleetEvaluation estimate;  // the mapper's estimate, per robot / pooled / joint
  bool exactly_once() const;
};

// Node stamps are matched to inquiry stamps within `stamp_tolerance_s` (CSV round trip).
FleetRunSummary SummarizeFleetRun(const io::Dataset& dataset,
                                  const std::vector<slam::RobotTrajectory>& estimates,
                                  double stamp_tolerance_s = 1e-6);

// The merged map: layout, tags, ground truth, odometry aligned per robot, the estimate under
// one alignment for all robots.
std::string RenderMergedMap(const io::Dataset& dataset,
                            const std::vector<slam::RobotTrajectory>& estimates,
                            const FleetRunSummary& summary, const std::string& title);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_FLEET_RUN_SUMMARY_H_
