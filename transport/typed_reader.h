#ifndef TAGFLEET_TRANSPORT_TYPED_READER_H_
#define TAGFLEET_TRANSPORT_TYPED_READER_H_

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/status.h"
#include "transport/dds_entity.h"
#include "transport/participant.h"
#include "transport/qos_profiles.h"
#include "transport/writer_binding.h"

namespace tagfleet::transport {

// Returns samples that dds_take lent out when the scope ends, however it ends.
class LoanGuard {
 public:
  LoanGuard(dds_entity_t reader, void** samples, int32_t count)
      : reader_(reader), samples_(samples), count_(count) {}
  ~LoanGuard() {
    if (count_ > 0) (void)dds_return_loan(reader_, samples_, count_);
  }
  LoanGuard(const LoanGuard&) = delete;
  LoanGuard& operator=(const LoanGuard&) = delete;

 private:
  dds_entity_t reader_;
  void** samples_;
  int32_t count_;
};

// The type-independent part of a reader: topic, reader, a read condition that triggers while
// the reader holds any sample, and a waitset of its own for WaitForData.
class ReaderEndpoint {
 public:
  // Creates topic and reader with the same QoS profile that writers of the topic use.
  [[nodiscard]] static StatusOr<ReaderEndpoint> Create(const Participant& participant,
                                                       const dds_topic_descriptor_t& descriptor,
                                                       std::string_view topic,
                                                       const QosProfile& qos,
                                                       std::string_view partition = {});
  // The same, reading from every one of `partitions` (MakeQos).
  [[nodiscard]] static StatusOr<ReaderEndpoint> Create(const Participant& participant,
                                                       const dds_topic_descriptor_t& descriptor,
                                                       std::string_view topic,
                                                       const QosProfile& qos,
                                                       const std::vector<std::string>& partitions);

  ReaderEndpoint(ReaderEndpoint&&) noexcept = default;
  // Children go before their parents: waitset and condition, then reader, then topic.
  ReaderEndpoint& operator=(ReaderEndpoint&& other) noexcept {
    waitset_.Reset();
    read_condition_.Reset();
    reader_.Reset();
    topic_name_ = std::move(other.topic_name_);
    topic_ = std::move(other.topic_);
    reader_ = std::move(other.reader_);
    read_condition_ = std::move(other.read_condition_);
    waitset_ = std::move(other.waitset_);
    loans_ = std::move(other.loans_);
    infos_ = std::move(other.infos_);
    return *this;
  }

  // Takes up to `max_samples` samples on loan and calls fn(const void* sample,
  // const dds_sample_info_t& info) for each, in reception order; samples with
  // info.valid_data == false carry only an instance state change. Returns the number taken.
  template <typename Fn>
  [[nodiscard]] StatusOr<size_t> TakeRaw(size_t max_samples, Fn&& fn) {
    if (max_samples == 0) return size_t{0};
    loans_.assign(max_samples, nullptr);  // loans_[0] == nullptr asks Cyclone to lend
    infos_.resize(max_samples);
    const auto max = static_cast<uint32_t>(max_samples);
    const dds_return_t n = dds_take(reader_.get(), loans_.data(), infos_.data(), max, max);
    if (n < 0) return DdsError(n, "dds_take(" + topic_name_ + ")");
    LoanGuard guard(reader_.get(), loans_.data(), n);
    for (int32_t i = 0; i < n; ++i) fn(static_cast<const void*>(loans_[i]), infos_[i]);
    return static_cast<size_t>(n);
  }

  // Blocks until the reader holds a sample or the timeout passes; true if it holds one.
  [[nodiscard]] StatusOr<bool> WaitForData(std::chrono::milliseconds timeout) const;
  [[nodiscard]] StatusOr<uint32_t> MatchedWriters() const;
  // Polls until at least `count` writers matched; kUnavailable on timeout.
  [[nodiscard]] Status WaitForWriters(uint32_t count, std::chrono::milliseconds timeout) const;
  // The matched writer `writer` (a sample's info.publication_handle) as it declared itself in
  // discovery: its partitions and participant; kNotFound once it is no longer matched.
  [[nodiscard]] StatusOr<MatchedWriter> FindMatchedWriter(dds_instance_handle_t writer) const;

  dds_entity_t reader() const { return reader_.get(); }
  // Attach this to a WaitSet to wait on several readers at once.
  dds_entity_t read_condition() const { return read_condition_.get(); }
  const std::string& topic_name() const { return topic_name_; }

 private:
  ReaderEndpoint() = default;

  std::string topic_name_;
  DdsEntity topic_;
  DdsEntity reader_;
  DdsEntity read_condition_;
  DdsEntity waitset_;
  std::vector<void*> loans_;
  std::vector<dds_sample_info_t> infos_;
};

// A reader of the generated type `Wire`, whose descriptor is passed at creation.
template <typename Wire>
class TypedReader {
 public:
  [[nodiscard]] static StatusOr<TypedReader> Create(const Participant& participant,
                                                    const dds_topic_descriptor_t& descriptor,
                                                    std::string_view topic, const QosProfile& qos,
                                                    std::string_view partition = {}) {
    TAGFLEET_ASSIGN_OR_RETURN(
        ReaderEndpoint endpoint,
        ReaderEndpoint::Create(participant, descriptor, topic, qos, partition));
    return TypedReader(std::move(endpoint));
  }

  // fn(const Wire& sample, const dds_sample_info_t& info); see ReaderEndpoint::TakeRaw.
  template <typename Fn>
  [[nodiscard]] StatusOr<size_t> Take(size_t max_samples, Fn&& fn) {
    return endpoint_.TakeRaw(max_samples, [&fn](const void* sample, const dds_sample_info_t& info) {
      fn(*static_cast<const Wire*>(sample), info);
    });
  }
  [[nodiscard]] StatusOr<bool> WaitForData(std::chrono::milliseconds timeout) const {
    return endpoint_.WaitForData(timeout);
  }
  [[nodiscard]] StatusOr<uint32_t> MatchedWriters() const { return endpoint_.MatchedWriters(); }
  [[nodiscard]] Status WaitForWriters(uint32_t count, std::chrono::milliseconds timeout) const {
    return endpoint_.WaitForWriters(count, timeout);
  }
  ReaderEndpoint& endpoint() { return endpoint_; }

 private:
  explicit TypedReader(ReaderEndpoint endpoint) : endpoint_(std::move(endpoint)) {}
  ReaderEndpoint endpoint_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_TYPED_READER_H_
