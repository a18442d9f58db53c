#include "transport/writer_binding.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "transport/robot_partition.h"

namespace tagfleet::transport {

WriterBinding::WriterBinding(std::string base, size_t max_writers)
    : base_(std::move(base)), max_writers_(max_writers == 0 ? 1 : max_writers) {}

const MatchedWriter* WriterBinding::Find(uint64_t writer, const LookupFn& lookup, Status* why) {
  if (auto it = writers_.find(writer); it != writers_.end()) return &it->second;
  StatusOr<MatchedWriter> found = lookup(writer);
  if (!found.ok()) {
    *why = found.status();
    return nullptr;
  }
  if (writers_.size() >= max_writers_) writers_.clear();
  return &writers_.emplace(writer, std::move(*found)).first->second;
}

CheckResult WriterBinding::Check(uint64_t writer, std::string_view robot, const LookupFn& lookup) {
  Status why;
  const MatchedWriter* w = Find(writer, lookup, &why);
  if (w == nullptr) {
    return Rejection{
        RejectReason::kRobotMismatch,
        fmt::format("robot '{}': its writer is no longer known ({})", robot, why.message())};
  }
  if (WriterSpeaksFor(w->partitions, base_, robot)) return std::nullopt;
  return Rejection{RejectReason::kRobotMismatch,
                   fmt::format("robot '{}' from a writer in partition(s) [{}], not in '{}'", robot,
                               fmt::join(w->partitions, ", "), RobotPartition(base_, robot))};
}

CheckResult WriterBinding::CheckHeartbeat(uint64_t writer, std::string_view node, bool agent,
                                          const LookupFn& lookup) {
  Status why;
  const MatchedWriter* w = Find(writer, lookup, &why);
  if (w == nullptr) {
    return Rejection{
        RejectReason::kRobotMismatch,
        fmt::format("node '{}': its writer is no longer known ({})", node, why.message())};
  }
  if (WriterMayPublishHeartbeat(w->partitions, base_, node, agent)) return std::nullopt;
  return Rejection{
      RejectReason::kRobotMismatch,
      agent ? fmt::format("agent '{}' from a writer in partition(s) [{}], not in the partition of "
                          "the robot it is the agent of",
                          node, fmt::join(w->partitions, ", "))
            : fmt::format("node '{}' (not an agent) from a writer in a robot's partition [{}]",
                          node, fmt::join(w->partitions, ", "))};
}

uint64_t WriterBinding::ParticipantOf(uint64_t writer, const LookupFn& lookup) {
  Status why;
  const MatchedWriter* w = Find(writer, lookup, &why);
  return w == nullptr ? 0 : w->participant;
}

}  // namespace tagfleet::transport
