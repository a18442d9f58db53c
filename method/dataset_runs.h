#ifndef TAGFLEET_METHOD_DATASET_RUNS_H_
#define TAGFLEET_METHOD_DATASET_RUNS_H_

#include <cstddef>
#include <functional>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/pipeline/calibration_trainer.h"
#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::method {

// Called with (events done, events total) while a dataset is fed; may be empty.
using FeedProgress = std::function<void(size_t, size_t)>;

struct TrainingRuns {
  std::vector<slam::TrainingRun> runs;  // One per robot with inquiries, in dataset robot order.
  // Inquiries dropped because their stamp lies outside the robot's odometry or ground truth.
  size_t skipped_inquiries = 0;
};

// The training input of Sect. IV-D: per robot its inquiries with the odometry pose and the true
// pose interpolated at each inquiry stamp. Fails if the dataset has no ground truth, or if a
// robot with inquiries has none.
[[nodiscard]] StatusOr<TrainingRuns> TrainingRunsFromDataset(const io::Dataset& dataset);

// Thread CPU time of each feed call that formed exactly one combined fingerprint (and so made
// one loop-closure query): building that fingerprint, detection, and adding its edges. An upper
// bound on the detection time per new fingerprint that, unlike the pipeline's wall-clock
// detection times, does not count time the thread spent preempted on a loaded machine.
struct FeedCpuTimes {
  std::vector<double> query_cpu_s;
};

// Feeds every robot's odometry and inquiries to `pipeline` in one global stamp order (odometry
// before inquiries of equal stamp), the order in which a mapper receives a live fleet, so that
// every fingerprint is compared with everything recorded before it by any robot. Flushes at the
// end.
[[nodiscard]] Status FeedDataset(const io::Dataset& dataset, slam::MappingPipeline& pipeline,
                                 const FeedProgress& progress = {},
                                 FeedCpuTimes* cpu_times = nullptr);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_DATASET_RUNS_H_
