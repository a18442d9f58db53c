#ifndef TAGFLEET_AGENTS_ROBOT_PACER_H_
#define TAGFLEET_AGENTS_ROBOT_PACER_H_

#include <chrono>

namespace tagfleet::agent {

// Maps stream time (event release stamps, s) to wall-clock time at `rate` stream seconds per
// wall second: rate 1 replays in real time, 20 twenty times faster, 0 releases everything at
// once (the agent is then limited only by its outbox window and DDS flow control). A late start
// (backpressure) is caught up, not shifted: events already due go out as fast as possible.
class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Pacer(double rate) : rate_(rate) {}

  // Stream time `first_release_s` happens at `wall_start`.
  void Start(Clock::time_point wall_start, double first_release_s) {
    wall_start_ = wall_start;
    first_release_s_ = first_release_s;
    started_ = true;
  }
  bool started() const { return started_; }

  Clock::time_point DueAt(double release_s) const {
    if (rate_ <= 0.0 || !started_) return wall_start_;
    const double wall_s = (release_s - first_release_s_) / rate_;
    return wall_start_ + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(wall_s < 0.0 ? 0.0 : wall_s));
  }
  bool Due(double release_s, Clock::time_point now) const { return DueAt(release_s) <= now; }

 private:
  double rate_;
  bool started_ = false;
  Clock::time_point wall_start_{};
  double first_release_s_ = 0.0;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_PACER_H_
