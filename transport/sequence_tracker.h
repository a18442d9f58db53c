#ifndef TAGFLEET_TRANSPORT_SEQUENCE_TRACKER_H_
#define TAGFLEET_TRANSPORT_SEQUENCE_TRACKER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "transport/rejection.h"

namespace tagfleet::transport {

// The last accepted (seq, stamp) of every robot on one sequenced topic; the inquiry and the
// odometry subscriber each have one. A robot numbers both topics in one seq space, so each topic
// sees gaps, which are accepted: the receiver's durability logic, not validation, decides what
// a gap means.
class SequenceTracker {
 public:
  explicit SequenceTracker(size_t max_sources = 4096) : max_sources_(max_sources) {}

  // kStaleSeq if seq <= the last accepted seq of `source` (a resend or a replay),
  // kStampBackwards if stamp_s < the last accepted stamp, kOutOfRange for a new source beyond
  // max_sources. Does not change the state.
  CheckResult Check(std::string_view source, uint64_t seq, double stamp_s) const;

  // Records an accepted sample; also seeds the state, e.g. from the mapper's log at start-up.
  void Accept(std::string_view source, uint64_t seq, double stamp_s);

  std::optional<uint64_t> last_seq(std::string_view source) const;
  size_t size() const { return last_.size(); }

 private:
  struct Last {
    uint64_t seq = 0;
    double stamp_s = 0.0;
  };
  size_t max_sources_;
  std::map<std::string, Last, std::less<>> last_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_SEQUENCE_TRACKER_H_
