#ifndef TAGFLEET_TRANSPORT_PUBLISHER_H_
#define TAGFLEET_TRANSPORT_PUBLISHER_H_

#include <chrono>
#include <cstdint>
#include <memory>

#include "common/status.h"
#include "transport/endpoint_options.h"
#include "transport/messages.h"
#include "transport/participant.h"

namespace tagfleet::transport {

class WriterEndpoint;

// Publishes one message type of messages.h on its topic (topics.h) with the topic's QoS.
// Instantiated for InquiryMsg, OdometryMsg, AckMsg, TrajectoryMsg, TagMapEntryMsg, TagChangeMsg,
// InventoryRequestMsg, InventoryReplyMsg and StatusMsg. Not thread-safe: one writing thread.
template <typename Msg>
class Publisher {
 public:
  [[nodiscard]] static StatusOr<Publisher> Create(const Participant& participant,
                                                  PublisherOptions options = {});

  // Converts, checks against the receivers' stateless rules and writes.
  //   kInvalidArgument   msg does not fit the wire or would be dropped by every receiver
  //   kUnavailable       a reliable reader's history stayed full beyond the topic's max
  //                      blocking time (flow control; keep the message and retry)
  // Inventory requests and replies are unregistered right after the write, so that neither
  // side keeps an instance per request.
  [[nodiscard]] Status Write(const Msg& msg);

  [[nodiscard]] StatusOr<uint32_t> MatchedSubscribers() const;
  [[nodiscard]] Status WaitForSubscribers(uint32_t count, std::chrono::milliseconds timeout) const;

  ~Publisher();
  Publisher(Publisher&&) noexcept;
  Publisher& operator=(Publisher&&) noexcept;

 private:
  Publisher(std::unique_ptr<WriterEndpoint> endpoint, PublisherOptions options);

  PublisherOptions options_;
  // Behind a pointer so that this header needs no DDS type (typed_writer.h).
  std::unique_ptr<WriterEndpoint> endpoint_;
};

extern template class Publisher<InquiryMsg>;
extern template class Publisher<OdometryMsg>;
extern template class Publisher<AckMsg>;
extern template class Publisher<TrajectoryMsg>;
extern template class Publisher<TagMapEntryMsg>;
extern template class Publisher<TagChangeMsg>;
extern template class Publisher<InventoryRequestMsg>;
extern template class Publisher<InventoryReplyMsg>;
extern template class Publisher<StatusMsg>;

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_PUBLISHER_H_
