#include "transport/writer_binding.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "transport/robot_partition.h"

namespace tagfleet::transport {

WriterBinding::WriterBinding(std::string base, size_t max_writers)
    : base_(std::move(base)), max_writers_(max_writers == 0 ? 1 : max_writers) {}

CheckResult WriterBinding::Check(uint64_t writer, std::string_view robot, const LookupFn& lookup) {
  auto it = partitions_.find(writer);
  if (it == partitions_.end()) {
    StatusOr<std::vector<std::string>> found = lookup(writer);
    if (!found.ok()) {
      return Rejection{RejectReason::kRobotMismatch,
                       fmt::format("robot '{}': its writer is no longer known ({})", robot,
                                   found.status().message())};
    }
    if (partitions_.size() >= max_writers_) partitions_.clear();
    it = partitions_.emplace(writer, std::move(*found)).first;
  }
  if (WriterSpeaksFor(it->second, base_, robot)) return std::nullopt;
  return Rejection{RejectReason::kRobotMismatch,
                   fmt::format("robot '{}' from a writer in partition(s) [{}], not in '{}'", robot,
                               fmt::join(it->second, ", "), RobotPartition(base_, robot))};
}

}  // namespace tagfleet::transport
