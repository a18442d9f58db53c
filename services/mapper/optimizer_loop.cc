#include "services/mapper/optimizer_loop.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include "slam/graph/closure_guard.h"
#include "telemetry/latency_histogram.h"

namespace tagfleet::mapper {

void OptimizerLoop::Start() {
  std::lock_guard<std::mutex> lock(mu_);
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { Loop(); });
}

void OptimizerLoop::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

OptimizerLoopStats OptimizerLoop::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

bool OptimizerLoop::RunRound() { return Round(/*low_priority_solve=*/false); }

bool OptimizerLoop::Round(bool low_priority_solve) {
  std::lock_guard<std::mutex> round_lock(round_mu_);
  const auto start = std::chrono::steady_clock::now();
  MapperCore::GraphCopy& copy = copy_;
  core_.UpdateCopy(copy);
  if (copy.graph.num_edges() == 0) return false;
  slam::OptimizerOptions options = core_.OptimizerOptions();
  options.max_seconds = options_.budget_s;
  options.max_iterations = std::min(options.max_iterations, options_.max_iterations);
  options.progress = nullptr;
  StatusOr<slam::SolveResult> solved = InternalError("the solve did not run");
  if (low_priority_solve && options_.nice > 0) {
    // Only the solve runs below the ingest thread's priority. The copy, the write-back and the
    // publication take locks the ingest thread waits for, and a holder at nice 10 is kept off
    // the CPU by every runnable normal-priority thread: measured on 30 000 nodes, catch-ups of
    // 0.3 ms (median) held the core's lock for up to 92 ms that way. Linux applies nice per
    // thread, and threads the solver starts inherit it.
    std::thread solver([&] {
      (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), options_.nice);
      solved = slam::Solve(copy.graph, options);
    });
    solver.join();
  } else {
    solved = slam::Solve(copy.graph, options);
  }
  const double solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  bool written = false;
  if (!solved.ok() || !solved->summary.usable) {
    spdlog::warn("mapper: optimisation round failed: {}",
                 solved.ok() ? solved->summary.message : solved.status().ToString());
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.failed;
  } else {
    written = core_.ApplySolution(copy.graph, solved->estimates);
    if (written && publish_) publish_();
    size_t inconsistent = 0;
    if (written) {
      const std::vector<double> chi2 = slam::EdgeChi2(copy.graph, solved->estimates);
      const double bound = slam::ClosureGuardOptions{}.chi2_bound;
      for (size_t e = 0; e < chi2.size(); ++e)
        if (copy.graph.edges()[e].kind == slam::EdgeKind::kLoopClosure && chi2[e] > bound)
          ++inconsistent;
    }
    std::lock_guard<std::mutex> lock(mu_);
    (written ? stats_.rounds : stats_.discarded)++;
    if (written) stats_.inconsistent_closures = inconsistent;
    stats_.last_solve_s = solve_s;
    stats_.last_nodes = copy.graph.num_nodes();
    stats_.last_round_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (options_.round_seconds != nullptr) options_.round_seconds->ObserveSince(start);
  return written;
}

void OptimizerLoop::Loop() {
  uint64_t solved_counter = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (wake_.wait_for(lock, options_.period, [this] { return stop_; })) return;
    }
    const uint64_t counter = core_.change_counter();
    if (counter == solved_counter) continue;
    // A discarded round leaves the counter unsolved, so the next round retries at once.
    // Solving uses what CPU is left over: ingest, acks and latest poses come first.
    if (Round(/*low_priority_solve=*/true)) solved_counter = counter;
  }
}

}  // namespace tagfleet::mapper
