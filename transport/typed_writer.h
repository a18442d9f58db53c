#ifndef TAGFLEET_TRANSPORT_TYPED_WRITER_H_
#define TAGFLEET_TRANSPORT_TYPED_WRITER_H_

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "common/status.h"
#include "transport/dds_entity.h"
#include "transport/participant.h"
#include "transport/qos_profiles.h"

namespace tagfleet::transport {

// The type-independent part of a writer: its own topic entity and the writer.
class WriterEndpoint {
 public:
  // Creates topic and writer with the same QoS profile that readers of the topic use.
  [[nodiscard]] static StatusOr<WriterEndpoint> Create(const Participant& participant,
                                                       const dds_topic_descriptor_t& descriptor,
                                                       std::string_view topic,
                                                       const QosProfile& qos,
                                                       std::string_view partition = {});

  WriterEndpoint(WriterEndpoint&&) noexcept = default;
  // The writer goes before the topic it uses.
  WriterEndpoint& operator=(WriterEndpoint&& other) noexcept {
    writer_.Reset();
    topic_name_ = std::move(other.topic_name_);
    topic_ = std::move(other.topic_);
    writer_ = std::move(other.writer_);
    return *this;
  }

  // kUnavailable if a reliable reader's history stayed full beyond the max blocking time.
  [[nodiscard]] Status WriteRaw(const void* sample);
  // Ends this writer's interest in the instance of `key_sample` (and, by the writer data
  // lifecycle policy, disposes it), so readers and writer can free it.
  [[nodiscard]] Status UnregisterRaw(const void* key_sample);
  [[nodiscard]] StatusOr<uint32_t> MatchedReaders() const;
  // Polls until at least `count` readers matched; kUnavailable on timeout.
  [[nodiscard]] Status WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const;

  dds_entity_t writer() const { return writer_.get(); }
  const std::string& topic_name() const { return topic_name_; }

 private:
  WriterEndpoint(std::string topic_name, DdsEntity topic, DdsEntity writer)
      : topic_name_(std::move(topic_name)), topic_(std::move(topic)), writer_(std::move(writer)) {}

  std::string topic_name_;
  DdsEntity topic_;
  DdsEntity writer_;
};

// A writer of the generated type `Wire`, whose descriptor is passed at creation.
template <typename Wire>
class TypedWriter {
 public:
  [[nodiscard]] static StatusOr<TypedWriter> Create(const Participant& participant,
                                                    const dds_topic_descriptor_t& descriptor,
                                                    std::string_view topic, const QosProfile& qos,
                                                    std::string_view partition = {}) {
    TAGFLEET_ASSIGN_OR_RETURN(
        WriterEndpoint endpoint,
        WriterEndpoint::Create(participant, descriptor, topic, qos, partition));
    return TypedWriter(std::move(endpoint));
  }

  [[nodiscard]] Status Write(const Wire& sample) { return endpoint_.WriteRaw(&sample); }
  [[nodiscard]] Status Unregister(const Wire& key_sample) {
    return endpoint_.UnregisterRaw(&key_sample);
  }
  [[nodiscard]] StatusOr<uint32_t> MatchedReaders() const { return endpoint_.MatchedReaders(); }
  [[nodiscard]] Status WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const {
    return endpoint_.WaitForReaders(count, timeout);
  }
  WriterEndpoint& endpoint() { return endpoint_; }

 private:
  explicit TypedWriter(WriterEndpoint endpoint) : endpoint_(std::move(endpoint)) {}
  WriterEndpoint endpoint_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_TYPED_WRITER_H_
