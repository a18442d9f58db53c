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

// Checks that a robot's sample came from a writer in that robot's partition (robot_partition.h),
// remembering each writer's partitions: discovery data is looked up once per writer, not per
// sample. For one thread (the subscriber's Take).
class WriterBinding {
 public:
  // The partitions of a matched writer by its instance handle; kNotFound once unmatched.
  using LookupFn = std::function<StatusOr<std::vector<std::string>>(uint64_t writer)>;

  // `base`: the subscriber's partition. At most `max_writers` writers are remembered; past that
  // the memory starts afresh (the writers still matched are looked up again).
  WriterBinding(std::string base, size_t max_writers);

  // nullopt if `writer` speaks for `robot`, else a kRobotMismatch rejection that names the
  // writer's partitions (or says it is gone: its data cannot be attributed any more).
  CheckResult Check(uint64_t writer, std::string_view robot, const LookupFn& lookup);

  size_t remembered() const { return partitions_.size(); }

 private:
  std::string base_;
  size_t max_writers_;
  std::unordered_map<uint64_t, std::vector<std::string>> partitions_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_WRITER_BINDING_H_
