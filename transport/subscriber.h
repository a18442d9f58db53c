#ifndef TAGFLEET_TRANSPORT_SUBSCRIBER_H_
#define TAGFLEET_TRANSPORT_SUBSCRIBER_H_

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "transport/endpoint_options.h"
#include "transport/entity_handle.h"
#include "transport/instance_tracker.h"
#include "transport/messages.h"
#include "transport/participant.h"
#include "transport/rate_limited_log.h"
#include "transport/rejection.h"
#include "transport/sequence_tracker.h"
#include "transport/writer_binding.h"

namespace tagfleet::transport {

class ReaderEndpoint;

// What a subscriber remembers between takes. Behind a pointer so that the subscriber stays
// movable while the counters stay put for threads that read them.
struct ReceiveState {
  explicit ReceiveState(SubscriberOptions o)
      : options(std::move(o)),
        sequences(options.limits.max_tracked_sources),
        // Two writers per source: an agent's restart leaves its old ones matched for a while.
        writers(options.partition, 2 * size_t{options.limits.max_tracked_sources}),
        instances(kMaxTrackedInstances),
        log(options.log_interval) {}

  SubscriberOptions options;
  SequenceTracker sequences;
  WriterBinding writers;          // Inquiry and odometry, and options.record_senders.
  std::vector<uint64_t> senders;  // The last Take's, with options.record_senders.
  // With options.record_senders: the open instances of each sender (instance_tracker.h).
  static constexpr size_t kMaxTrackedInstances = 1 << 20;
  InstanceTracker instances;
  RejectCounters rejects;
  std::atomic<uint64_t> accepted{0};
  std::atomic<uint64_t> passed_backwards{0};  // Also in `accepted`.
  RateLimitedLog log;
};

// Receives one message type of messages.h from its topic with the topic's QoS, and validates
// every sample: a sample that breaks a rule of docs/wire-protocol.md is dropped, counted per
// reason and logged at most once per reason per log_interval; it never reaches the caller.
// Inquiries and odometry are read from every robot's partition (robot_partition.h), and a
// sample from a writer outside the partition of the robot it names is refused (kRobotMismatch).
// Instantiated for the same types as Publisher. Take is for one thread; rejects() and
// accepted() may be read from any.
template <typename Msg>
class Subscriber {
 public:
  // InquiryMsg needs options.known_antennas (valid, distinct names) and options.dictionary.
  [[nodiscard]] static StatusOr<Subscriber> Create(const Participant& participant,
                                                   SubscriberOptions options = {});

  // Takes up to `max_samples` samples and returns the valid ones in reception order; does not
  // block. Instance state changes without data (a writer went away) are skipped.
  [[nodiscard]] StatusOr<std::vector<Msg>> Take(size_t max_samples = 256);

  // Blocks until a sample is waiting or the timeout passes; true if one is waiting.
  [[nodiscard]] StatusOr<bool> WaitForData(std::chrono::milliseconds timeout) const;
  [[nodiscard]] StatusOr<uint32_t> MatchedPublishers() const;
  [[nodiscard]] Status WaitForPublishers(uint32_t count, std::chrono::milliseconds timeout) const;

  // Inquiry and odometry: sets the last accepted seq and stamp of `robot`, e.g. from the
  // mapper's log after a restart, so that resends at or below it come out as kStaleSeq drops
  // instead of duplicates. Other topics ignore it.
  void SeedSequence(std::string_view robot, uint64_t seq, double stamp_s) {
    state_->sequences.Accept(robot, seq, stamp_s);
  }

  // With SubscriberOptions::record_senders: for each message the last Take returned, in order,
  // the DDS instance handle of the participant that wrote it (0: its writer is no longer known).
  // Empty otherwise.
  const std::vector<uint64_t>& senders() const { return state_->senders; }
  // With SubscriberOptions::record_senders: the instances `participant` (as in senders()) holds
  // open in this reader, as of the last Take. For one thread, as Take.
  size_t open_instances(uint64_t participant) const { return state_->instances.open(participant); }

  const RejectCounters& rejects() const { return state_->rejects; }
  uint64_t accepted() const { return state_->accepted.load(std::memory_order_relaxed); }
  // Accepted samples that SubscriberOptions::pass_backwards_seq let through.
  uint64_t passed_backwards() const {
    return state_->passed_backwards.load(std::memory_order_relaxed);
  }
  // For WaitSet::Attach.
  EntityHandle read_condition() const;

  ~Subscriber();
  Subscriber(Subscriber&&) noexcept;
  Subscriber& operator=(Subscriber&&) noexcept;

 private:
  Subscriber(std::unique_ptr<ReaderEndpoint> endpoint, std::unique_ptr<ReceiveState> state);

  // Behind a pointer so that this header needs no DDS type (typed_reader.h).
  std::unique_ptr<ReaderEndpoint> endpoint_;
  std::unique_ptr<ReceiveState> state_;
};

extern template class Subscriber<InquiryMsg>;
extern template class Subscriber<OdometryMsg>;
extern template class Subscriber<AckMsg>;
extern template class Subscriber<TrajectoryMsg>;
extern template class Subscriber<TagMapEntryMsg>;
extern template class Subscriber<TagChangeMsg>;
extern template class Subscriber<InventoryRequestMsg>;
extern template class Subscriber<InventoryReplyMsg>;
extern template class Subscriber<StatusMsg>;

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_SUBSCRIBER_H_
