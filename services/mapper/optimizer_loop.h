#ifndef TAGFLEET_SERVICES_MAPPER_OPTIMIZER_LOOP_H_
#define TAGFLEET_SERVICES_MAPPER_OPTIMIZER_LOOP_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "services/mapper/mapper_core.h"

namespace tagfleet::telemetry {
class LatencyHistogram;
}  // namespace tagfleet::telemetry

namespace tagfleet::mapper {

struct OptimizerLoopOptions {
  std::chrono::milliseconds period{200};  // From the end of one round to the start of the next.
  double budget_s = 0.5;                  // Ceres wall-clock budget of one round.
  int max_iterations = 20;
  // Scheduling priority of the background solve below the ingest thread (the rest of a round,
  // which takes the core's lock, runs at normal priority).
  int nice = 10;
  // Every round's duration (written, discarded or failed) is observed here, if given.
  telemetry::LatencyHistogram* round_seconds = nullptr;
};

struct OptimizerLoopStats {
  uint64_t rounds = 0;     // Solutions written back.
  uint64_t discarded = 0;  // Solutions dropped because components merged during the solve.
  uint64_t failed = 0;     // Unusable solutions.
  double last_round_s = 0.0;
  double last_solve_s = 0.0;
  size_t last_nodes = 0;
  // Loop closures whose chi2 at the last written solution exceeds the closure guard's bound:
  // what the final solve would drop (a background round keeps them, under the robust loss).
  size_t inconsistent_closures = 0;
};

// Background optimisation (docs/mapper.md, "Optimisation"): whenever the graph has grown, bring
// its copy up to date under the core's lock, solve the copy outside the lock, warm-started from the
// current estimates, within a time and iteration budget, write the solution back (nodes added
// meanwhile are chained on), and hand the corrected trajectories to `publish`.
class OptimizerLoop {
 public:
  using Publish = std::function<void()>;
  OptimizerLoop(MapperCore& core, OptimizerLoopOptions options, Publish publish)
      : core_(core), options_(options), publish_(std::move(publish)) {}
  ~OptimizerLoop() { Stop(); }

  void Start();
  // Lets the running round finish (its solution is written back and published), then returns.
  void Stop();
  OptimizerLoopStats stats() const;

  // One round on the calling thread, whether or not the graph changed; false if no solution was
  // written back. For tests and the benchmark.
  bool RunRound();

 private:
  void Loop();
  // With `low_priority_solve`, the solve runs on a thread of its own at options_.nice.
  bool Round(bool low_priority_solve);

  MapperCore& core_;
  const OptimizerLoopOptions options_;
  Publish publish_;
  std::thread thread_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false;
  OptimizerLoopStats stats_;
  // Serialises rounds (the loop's and RunRound's callers) over copy_.
  std::mutex round_mu_;
  // Kept between rounds, so that each round only catches it up with the live graph.
  MapperCore::GraphCopy copy_;
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_OPTIMIZER_LOOP_H_
