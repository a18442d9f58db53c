#include "transport/subscriber.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <string>
#include <type_traits>

#include "transport/codecs.h"
#include "transport/conversions.h"
#include "transport/robot_partition.h"
#include "transport/typed_reader.h"

namespace tagfleet::transport {
namespace {

// A source id as it may be printed: ids that break the syntax are what bad samples carry.
std::string Printable(std::string_view source) {
  constexpr size_t kMaxShown = 64;
  std::string out;
  for (char c : source.substr(0, kMaxShown)) {
    const auto u = static_cast<unsigned char>(c);
    out.push_back(u >= 0x20 && u < 0x7f ? c : '?');
  }
  if (source.size() > kMaxShown) out += "...";
  return out;
}

Status CheckInquiryOptions(const SubscriberOptions& options) {
  if (options.dictionary == nullptr) {
    return InvalidArgumentError("an inquiry subscriber needs SubscriberOptions::dictionary");
  }
  if (options.known_antennas.empty()) {
    return InvalidArgumentError("an inquiry subscriber needs SubscriberOptions::known_antennas");
  }
  for (size_t i = 0; i < options.known_antennas.size(); ++i) {
    const std::string& name = options.known_antennas[i];
    TAGFLEET_RETURN_IF_ERROR(CheckId(name, IdKind::kAntenna));
    if (std::find(options.known_antennas.begin(), options.known_antennas.begin() + i, name) !=
        options.known_antennas.begin() + i) {
      return InvalidArgumentError(fmt::format("antenna name '{}' listed twice", name));
    }
  }
  return Status::Ok();
}

}  // namespace

template <typename Msg>
StatusOr<Subscriber<Msg>> Subscriber<Msg>::Create(const Participant& participant,
                                                  SubscriberOptions options) {
  using C = Codec<Msg>;
  if constexpr (std::is_same_v<Msg, InquiryMsg>) {
    TAGFLEET_RETURN_IF_ERROR(CheckInquiryOptions(options));
  }
  std::vector<std::string> partitions;
  if constexpr (C::kRobotBound) {
    partitions = {RobotPartitionPattern(options.partition)};
  } else if constexpr (C::kNodeBound) {
    partitions = {options.partition, RobotPartitionPattern(options.partition)};
  } else {
    partitions = {options.partition};
  }
  TAGFLEET_ASSIGN_OR_RETURN(
      ReaderEndpoint endpoint,
      ReaderEndpoint::Create(participant, C::Descriptor(), C::kTopic, C::Qos(), partitions));
  return Subscriber(std::make_unique<ReaderEndpoint>(std::move(endpoint)),
                    std::make_unique<ReceiveState>(std::move(options)));
}

template <typename Msg>
Subscriber<Msg>::Subscriber(std::unique_ptr<ReaderEndpoint> endpoint,
                            std::unique_ptr<ReceiveState> state)
    : endpoint_(std::move(endpoint)), state_(std::move(state)) {}
template <typename Msg>
Subscriber<Msg>::~Subscriber() = default;
template <typename Msg>
Subscriber<Msg>::Subscriber(Subscriber&&) noexcept = default;
template <typename Msg>
Subscriber<Msg>& Subscriber<Msg>::operator=(Subscriber&&) noexcept = default;

template <typename Msg>
StatusOr<bool> Subscriber<Msg>::WaitForData(std::chrono::milliseconds timeout) const {
  return endpoint_->WaitForData(timeout);
}
template <typename Msg>
StatusOr<uint32_t> Subscriber<Msg>::MatchedPublishers() const {
  return endpoint_->MatchedWriters();
}
template <typename Msg>
Status Subscriber<Msg>::WaitForPublishers(uint32_t count, std::chrono::milliseconds timeout) const {
  return endpoint_->WaitForWriters(count, timeout);
}
template <typename Msg>
EntityHandle Subscriber<Msg>::read_condition() const {
  return endpoint_->read_condition();
}

template <typename Msg>
StatusOr<std::vector<Msg>> Subscriber<Msg>::Take(size_t max_samples) {
  using C = Codec<Msg>;
  using Wire = typename C::Wire;
  ReceiveState& state = *state_;
  const std::string& topic = endpoint_->topic_name();
  std::vector<Msg> out;
  const WriterBinding::LookupFn matched_writer = [this](uint64_t writer) {
    return endpoint_->FindMatchedWriter(writer);
  };
  state.senders.clear();

  auto drop = [&](std::string_view source, const Rejection& rejection) {
    state.rejects.Add(rejection.reason);
    // A resend after a reconnect is expected traffic, not a fault of the sender.
    const auto level =
        rejection.reason == RejectReason::kStaleSeq ? spdlog::level::debug : spdlog::level::warn;
    state.log.Log(static_cast<uint64_t>(rejection.reason), level,
                  "{}: dropped a sample from '{}': {} ({})", topic, Printable(source),
                  RejectReasonName(rejection.reason), rejection.detail);
  };

  StatusOr<size_t> taken =
      endpoint_->TakeRaw(max_samples, [&](const void* raw, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          if (state.options.record_senders && info.instance_state != DDS_IST_ALIVE)
            state.instances.Closed(info.instance_handle);
          return;
        }
        const Wire& wire = *static_cast<const Wire*>(raw);
        uint64_t sender = 0;
        if (state.options.record_senders) {
          sender = state.writers.ParticipantOf(info.publication_handle, matched_writer);
          // Whatever the sample holds, its instance is open in the reader. One unregistered before
          // this take arrives with its data, not on its own.
          if (info.instance_state == DDS_IST_ALIVE) {
            state.instances.Opened(info.instance_handle, sender);
          } else {
            state.instances.Closed(info.instance_handle);
          }
        }
        if constexpr (kHasClientId<Msg>) {
          if (!state.options.only_client_id.empty() &&
              WireString(wire.client_id) != state.options.only_client_id) {
            return;
          }
        }
        const std::string_view source = C::Source(wire);
        CheckResult rejection = C::Check(wire, &state.options.known_antennas, state.options.limits);
        if constexpr (C::kRobotBound) {
          if (!rejection) {
            rejection = state.writers.Check(info.publication_handle, source, matched_writer);
          }
        } else if constexpr (C::kNodeBound) {
          if (!rejection) {
            rejection = state.writers.CheckHeartbeat(info.publication_handle, source,
                                                     C::IsAgent(wire), matched_writer);
          }
        }
        bool backwards = false;
        if (!rejection && C::kSequenced) {
          if (state.options.pass_backwards_seq) {
            const std::optional<uint64_t> last = state.sequences.last_seq(source);
            backwards = last && C::Seq(wire) <= *last;
          }
          if (!backwards) rejection = state.sequences.Check(source, C::Seq(wire), C::Stamp(wire));
        }
        if constexpr (std::is_same_v<Msg, InquiryMsg>) {
          if (!rejection && state.options.admit_inquiry) {
            rejection =
                state.options.admit_inquiry(source, CountNewTags(wire, *state.options.dictionary));
          }
        }
        if (rejection) {
          drop(source, *rejection);
          return;
        }
        StatusOr<Msg> msg = C::Decode(wire, state.options);
        if (!msg.ok()) {
          // Check passed, so this is a gap between validation.cc and conversions.cc.
          drop(source, Rejection{RejectReason::kOutOfRange, msg.status().message()});
          return;
        }
        if (backwards) {
          state.passed_backwards.fetch_add(1, std::memory_order_relaxed);
        } else if (C::kSequenced) {
          state.sequences.Accept(source, C::Seq(wire), C::Stamp(wire));
        }
        state.accepted.fetch_add(1, std::memory_order_relaxed);
        if (state.options.record_senders) state.senders.push_back(sender);
        out.push_back(std::move(*msg));
      });
  if (!taken.ok()) return taken.status();
  return out;
}

template class Subscriber<InquiryMsg>;
template class Subscriber<OdometryMsg>;
template class Subscriber<AckMsg>;
template class Subscriber<TrajectoryMsg>;
template class Subscriber<TagMapEntryMsg>;
template class Subscriber<TagChangeMsg>;
template class Subscriber<InventoryRequestMsg>;
template class Subscriber<InventoryReplyMsg>;
template class Subscriber<StatusMsg>;

}  // namespace tagfleet::transport
