#ifndef TAGFLEET_TRANSPORT_WRITER_BINDING_H_
#define TAGFLEET_TRANSPORT_WRITER_BINDING_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "transport/rejection.h"

namespace tagfleet::transport {

// What discovery says of a matched writer.
struct MatchedWriter {
  std::vector<std::string> partitions;
  uint64_t participant = 0;  // The instance handle of the writer's participant.
};

// The matched writers of one reader, looked up once per writer rather than per sample: checks
// that a robot's sample or an agent's heartbeat came from a writer in that robot's partition
// and a service's heartbeat from outside every robot's (robot_partition.h), and names the
// participant a sample came from. For one thread (the subscriber's Take).
class WriterBinding {
 public:
  // A matched writer by its instance handle; kNotFound once unmatched.
  using LookupFn = std::function<StatusOr<MatchedWriter>(uint64_t writer)>;

  // `base`: the subscriber's partition. At most `max_writers` writers are remembered; past that
  // the memory starts afresh (the writers still matched are looked up again).
  WriterBinding(std::string base, size_t max_writers);

  // nullopt if `writer` speaks for `robot`, else a kRobotMismatch rejection that names the
  // writer's partitions (or says it is gone: its data cannot be attributed any more).
  CheckResult Check(uint64_t writer, std::string_view robot, const LookupFn& lookup);

  // nullopt if `writer` may publish the heartbeat of `node` (an agent's if `agent`):
  // WriterMayPublishHeartbeat (robot_partition.h); else a kRobotMismatch rejection.
  CheckResult CheckHeartbeat(uint64_t writer, std::string_view node, bool agent,
                             const LookupFn& lookup);

  // The participant of `writer`; 0 if it is no longer matched.
  uint64_t ParticipantOf(uint64_t writer, const LookupFn& lookup);

  size_t remembered() const { return writers_.size(); }

 private:
  // The remembered or looked-up writer; nullptr (and `why`) once it is no longer matched.
  const MatchedWriter* Find(uint64_t writer, const LookupFn& lookup, Status* why);

  std::string base_;
  size_t max_writers_;
  std::unordered_map<uint64_t, MatchedWriter> writers_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_WRITER_BINDING_H_
