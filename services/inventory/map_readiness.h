#ifndef TAGFLEET_SERVICES_INVENTORY_MAP_READINESS_H_
#define TAGFLEET_SERVICES_INVENTORY_MAP_READINESS_H_

#include <chrono>

namespace tagfleet::inventory {

// Decides when a starting replica holds the whole tag map and may answer queries.
//
// A replica that starts late gets the map from the mapper's transient-local history, which
// Cyclone delivers as retransmissions over some time after the match; DDS does not say when
// that history is complete. A replica that answered meanwhile would call tags "not seen" that
// are still on their way, and answer differently from its peers. So a replica is ready once the
// tag map stream has been quiet for `settle` after the first sample (the history arrives in
// bursts separated by at most a few heartbeat and NACK delays, ~0.1 s each on Cyclone's
// defaults), or `max_wait` after the first sample when a busy mapper never pauses that long.
// Readiness is latched: later updates, or a restarted mapper republishing, are answered from
// the map as it stands. Not thread-safe.
class MapReadiness {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    // Zero: ready at the first sample.
    Clock::duration settle = std::chrono::milliseconds(500);
    Clock::duration max_wait = std::chrono::seconds(10);
  };

  explicit MapReadiness(Options options) : options_(options) {}

  void OnSamples(Clock::time_point now) {
    if (!any_samples_) first_ = now;
    any_samples_ = true;
    last_ = now;
  }

  bool Ready(Clock::time_point now) {
    if (!ready_ && any_samples_) {
      ready_ = now - last_ >= options_.settle || now - first_ >= options_.max_wait;
    }
    return ready_;
  }

  bool any_samples() const { return any_samples_; }

 private:
  Options options_;
  bool any_samples_ = false;
  Clock::time_point first_{};
  Clock::time_point last_{};
  bool ready_ = false;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_MAP_READINESS_H_
