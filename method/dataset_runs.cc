#include "method/dataset_runs.h"

#include <time.h>

#include <algorithm>
#include <cstdint>
#include <string>

namespace tagfleet::method {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

StatusOr<TrainingRuns> TrainingRunsFromDataset(const io::Dataset& dataset) {
  if (!dataset.has_ground_truth())
    return FailedPreconditionError(
        "the training dataset has no ground truth (ground_truth.csv): calibration needs the true "
        "pose of every fingerprint");
  TrainingRuns out;
  for (const std::string& robot : dataset.Robots()) {
    const std::vector<const slam::Inquiry*> inquiries = dataset.InquiriesOf(robot);
    if (inquiries.empty()) continue;
    const slam::Trajectory odometry = dataset.OdometryOf(robot);
    const slam::Trajectory truth = dataset.GroundTruthOf(robot);
    if (truth.empty())
      return FailedPreconditionError("robot " + robot +
                                     " has inquiries but no ground truth in the training dataset");
    slam::TrainingRun run;
    run.robot = robot;
    for (const slam::Inquiry* inquiry : inquiries) {
      // Extrapolating either pose would invent a recording position.
      if (!odometry.Covers(inquiry->stamp_s) || !truth.Covers(inquiry->stamp_s)) {
        ++out.skipped_inquiries;
        continue;
      }
      run.inquiries.push_back(*inquiry);
      run.odometry.push_back(odometry.At(inquiry->stamp_s));
      run.truth.push_back(truth.At(inquiry->stamp_s));
    }
    if (!run.inquiries.empty()) out.runs.push_back(std::move(run));
  }
  if (out.runs.empty())
    return FailedPreconditionError(
        "the training dataset has no inquiry within the time span of its odometry and ground "
        "truth");
  return out;
}

Status FeedDataset(const io::Dataset& dataset, slam::MappingPipeline& pipeline,
                   const FeedProgress& progress, FeedCpuTimes* cpu_times) {
  struct Event {
    double stamp_s;
    bool inquiry;  // false: odometry, which goes first at equal stamps.
    size_t index;
  };
  std::vector<Event> events;
  events.reserve(dataset.odometry.size() + dataset.inquiries.size());
  for (size_t i = 0; i < dataset.odometry.size(); ++i)
    events.push_back({dataset.odometry[i].stamp_s, false, i});
  for (size_t i = 0; i < dataset.inquiries.size(); ++i)
    events.push_back({dataset.inquiries[i].stamp_s, true, i});
  // Stable: per robot the dataset order (by stamp) is kept, and robots with equal stamps keep
  // the dataset's robot order.
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    if (a.stamp_s != b.stamp_s) return a.stamp_s < b.stamp_s;
    return !a.inquiry && b.inquiry;
  });

  const size_t step = std::max<size_t>(1, events.size() / 100);
  for (size_t k = 0; k < events.size(); ++k) {
    const Event& e = events[k];
    const int64_t queries_before = pipeline.stats().combined;
    const double cpu_before = cpu_times ? ThreadCpuSeconds() : 0.0;
    if (e.inquiry) {
      TAGFLEET_RETURN_IF_ERROR(pipeline.AddInquiry(dataset.inquiries[e.index]));
    } else {
      const slam::StampedPose& odo = dataset.odometry[e.index];
      TAGFLEET_RETURN_IF_ERROR(pipeline.AddOdometry(odo.robot, odo.stamp_s, odo.pose));
    }
    if (cpu_times && pipeline.stats().combined == queries_before + 1)
      cpu_times->query_cpu_s.push_back(ThreadCpuSeconds() - cpu_before);
    if (progress && (k + 1) % step == 0) progress(k + 1, events.size());
  }
  TAGFLEET_RETURN_IF_ERROR(pipeline.Flush());
  if (progress) progress(events.size(), events.size());
  return Status::Ok();
}

}  // namespace tagfleet::method
