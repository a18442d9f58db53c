#ifndef TAGFLEET_AGENTS_ROBOT_DATASET_SOURCE_H_
#define TAGFLEET_AGENTS_ROBOT_DATASET_SOURCE_H_

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "agents/robot/agent_event.h"
#include "agents/robot/event_source.h"
#include "common/status.h"
#include "io/dataset.h"

namespace tagfleet::agent {

// One robot's rows of an in-memory dataset as an event stream. Odometry keeps its order; every
// inquiry is released with the first odometry sample whose stamp is at or after its own (the
// dataset reader guarantees that one exists), right after that sample.
class DatasetSource : public EventSource {
 public:
  // kNotFound if the dataset has no odometry for `robot` (the message lists the robots it has).
  [[nodiscard]] static StatusOr<std::unique_ptr<DatasetSource>> Create(io::Dataset dataset,
                                                                       const std::string& robot,
                                                                       std::string description);

  const AgentEvent* Peek() const override {
    return next_ < events_.size() ? &events_[next_] : nullptr;
  }
  void Pop() override { ++next_; }
  const std::vector<std::string>& antenna_names() const override {
    return dataset_.antenna_names;
  }
  const slam::TagDictionary& dictionary() const override { return dataset_.tags; }
  size_t total_odometry() const override { return total_odometry_; }
  size_t total_inquiries() const override { return total_inquiries_; }
  std::string description() const override { return description_; }

  // The full stream, for tests.
  const std::vector<AgentEvent>& events() const { return events_; }

 private:
  DatasetSource() = default;

  io::Dataset dataset_;
  std::string description_;
  std::vector<AgentEvent> events_;
  size_t next_ = 0;
  size_t total_odometry_ = 0;
  size_t total_inquiries_ = 0;
};

// The stream of one robot's rows in a dataset folder (a multi-robot dataset is fine).
[[nodiscard]] StatusOr<std::unique_ptr<EventSource>> OpenReplaySource(
    const std::filesystem::path& dataset_dir, const std::string& robot);

// Runs the simulator in-process (sim/simulator.h) with the scenario's default fleet and streams
// `robot`'s part. The simulator is deterministic in (scenario, seed), so every agent of a fleet
// that is given the same seed sees the same warehouse, and `tagfleet simulate` with that seed
// writes the ground truth of the same run.
[[nodiscard]] StatusOr<std::unique_ptr<EventSource>> OpenSimSource(const std::string& scenario,
                                                                   uint64_t seed,
                                                                   const std::string& robot);

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_DATASET_SOURCE_H_
