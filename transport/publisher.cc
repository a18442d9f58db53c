#include "transport/publisher.h"

#include <fmt/format.h>

#include "common/identifier.h"
#include "transport/codecs.h"
#include "transport/robot_partition.h"
#include "transport/typed_writer.h"

namespace tagfleet::transport {

template <typename Msg>
StatusOr<Publisher<Msg>> Publisher<Msg>::Create(const Participant& participant,
                                                PublisherOptions options) {
  using C = Codec<Msg>;
  if constexpr (std::is_same_v<Msg, InquiryMsg>) {
    if (options.dictionary == nullptr) {
      return InvalidArgumentError("an inquiry publisher needs PublisherOptions::dictionary");
    }
  }
  std::string partition = options.partition;
  if constexpr (C::kRobotBound) {
    TAGFLEET_RETURN_IF_ERROR(
        CheckId(options.robot, IdKind::kRobot)
            .WithContext(fmt::format("{} publisher: PublisherOptions::robot", C::kTopic)));
    partition = RobotPartition(options.partition, options.robot);
  }
  if constexpr (C::kNodeBound) {
    if (!options.robot.empty()) {
      TAGFLEET_RETURN_IF_ERROR(
          CheckId(options.robot, IdKind::kRobot)
              .WithContext(fmt::format("{} publisher: PublisherOptions::robot", C::kTopic)));
      partition = RobotPartition(options.partition, options.robot);
    }
  }
  TAGFLEET_ASSIGN_OR_RETURN(
      WriterEndpoint endpoint,
      WriterEndpoint::Create(participant, C::Descriptor(), C::kTopic, C::Qos(), partition));
  return Publisher(std::make_unique<WriterEndpoint>(std::move(endpoint)), std::move(options));
}

template <typename Msg>
Publisher<Msg>::Publisher(std::unique_ptr<WriterEndpoint> endpoint, PublisherOptions options)
    : options_(std::move(options)), endpoint_(std::move(endpoint)) {}
template <typename Msg>
Publisher<Msg>::~Publisher() = default;
template <typename Msg>
Publisher<Msg>::Publisher(Publisher&&) noexcept = default;
template <typename Msg>
Publisher<Msg>& Publisher<Msg>::operator=(Publisher&&) noexcept = default;

template <typename Msg>
StatusOr<uint32_t> Publisher<Msg>::MatchedSubscribers() const {
  return endpoint_->MatchedReaders();
}
template <typename Msg>
Status Publisher<Msg>::WaitForSubscribers(uint32_t count, std::chrono::milliseconds timeout) const {
  return endpoint_->WaitForReaders(count, timeout);
}

template <typename Msg>
Status Publisher<Msg>::Write(const Msg& msg) {
  using C = Codec<Msg>;
  typename C::Holder holder;
  TAGFLEET_RETURN_IF_ERROR(C::Encode(msg, options_, &holder).WithContext(endpoint_->topic_name()));
  if constexpr (C::kRobotBound) {
    if (C::Source(holder.sample) != options_.robot) {
      return InvalidArgumentError(fmt::format("{}: a publisher of robot '{}' cannot write as '{}'",
                                              endpoint_->topic_name(), options_.robot,
                                              C::Source(holder.sample)));
    }
  }
  if constexpr (C::kNodeBound) {
    // What every reader's WriterMayPublishHeartbeat would drop.
    const bool agent = C::IsAgent(holder.sample);
    if (agent != !options_.robot.empty() ||
        (agent && C::Source(holder.sample) != AgentNodeName(options_.robot))) {
      return InvalidArgumentError(
          options_.robot.empty()
              ? fmt::format("{}: an agent's heartbeat needs a publisher of its robot "
                            "(PublisherOptions::robot)",
                            endpoint_->topic_name())
              : fmt::format("{}: a publisher of robot '{}' writes the heartbeat of agent '{}' "
                            "only, not of {} '{}'",
                            endpoint_->topic_name(), options_.robot, AgentNodeName(options_.robot),
                            agent ? "agent" : "node", C::Source(holder.sample)));
    }
  }
  if (CheckResult rejection = C::Check(holder.sample, nullptr, ValidationLimits{})) {
    return InvalidArgumentError(
        fmt::format("{}: receivers would drop this message: {} ({})", endpoint_->topic_name(),
                    RejectReasonName(rejection->reason), rejection->detail));
  }
  TAGFLEET_RETURN_IF_ERROR(endpoint_->WriteRaw(&holder.sample));
  if constexpr (C::kUnregisterAfterWrite) {
    TAGFLEET_RETURN_IF_ERROR(endpoint_->UnregisterRaw(&holder.sample));
  }
  return Status::Ok();
}

template class Publisher<InquiryMsg>;
template class Publisher<OdometryMsg>;
template class Publisher<AckMsg>;
template class Publisher<TrajectoryMsg>;
template class Publisher<TagMapEntryMsg>;
template class Publisher<TagChangeMsg>;
template class Publisher<InventoryRequestMsg>;
template class Publisher<InventoryReplyMsg>;
template class Publisher<StatusMsg>;

}  // namespace tagfleet::transport
