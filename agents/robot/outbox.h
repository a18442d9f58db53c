#ifndef TAGFLEET_AGENTS_ROBOT_OUTBOX_H_
#define TAGFLEET_AGENTS_ROBOT_OUTBOX_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <variant>
#include <vector>

#include "transport/messages.h"

namespace tagfleet::agent {

using OutboxMessage = std::variant<transport::OdometryMsg, transport::InquiryMsg>;

inline uint64_t SeqOf(const OutboxMessage& m) {
  return std::visit([](const auto& msg) { return msg.seq; }, m);
}

struct OutboxOptions {
  // Messages held (sent or not, all above the watermark). When full, the agent stops taking
  // from its source (backpressure) instead of dropping anything.
  size_t capacity = 8192;
  // Messages sent but not yet acknowledged. A sliding window: it keeps the unread part of the
  // mapper's reader histories (keep-all 1024 inquiries, keep-last 2000 odometry per robot) from
  // overflowing, so that a slow mapper slows the agent down instead of losing odometry.
  size_t max_in_flight = 1000;
  // Resend everything unacknowledged when the watermark has not moved for this long although
  // messages are in flight: covers losses no match or incarnation change reveals.
  std::chrono::milliseconds stall_timeout{2000};
};

// Why the outbox went back to resending from the watermark.
enum class RewindCause { kReconnect, kIncarnation, kStall };

// The agent's half of the delivery protocol (docs/fleet.md): numbers every message of one
// robot, odometry and inquiries alike, in one sequence space from 1 in publish order; keeps
// every message above the mapper's ack watermark W; hands out messages to (re)send in seq
// order. Knows nothing of DDS: the agent loop asks NextToSend, writes, and reports MarkSent.
// Not thread-safe.
class Outbox {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Outbox(OutboxOptions options = {}) : options_(options) {}

  // True when Add would exceed the capacity: the source must wait.
  bool full() const { return entries_.size() >= options_.capacity; }

  // Gives the message the next seq (setting its seq field) and keeps it, unless that seq is at
  // or below the watermark already, i.e. the mapper made it durable in an earlier run of this
  // agent (a replay restarted from the beginning); such a message is counted and dropped.
  // Returns the seq. Requires !full().
  uint64_t Add(OutboxMessage message);

  // Takes over what an earlier run of this agent left unacknowledged (its spool): `held` in seq
  // order, every seq at most `last_seq`, which the next Add continues after. Requires an outbox
  // that has not been used yet. `held` may exceed the capacity; the source then waits.
  void Restore(std::vector<OutboxMessage> held, uint64_t last_seq);

  // The next message to write, or nullptr when every held message has been sent since the last
  // rewind or the in-flight window is full.
  const OutboxMessage* NextToSend() const;
  // The message NextToSend returned was written.
  void MarkSent(Clock::time_point now);

  enum class AckResult {
    kIgnored,             // incarnation 0: not a valid ack
    kUnchanged,           // same incarnation, watermark not above the known one
    kAdvanced,            // watermark rose; acknowledged messages dropped
    kNewIncarnation,      // a (re)started mapper: dropped what it holds, rewound to resend
    kWatermarkBackwards,  // a new incarnation acknowledges less than the previous one did
  };
  // Handles the mapper's ack for this robot (both watermark fields are equal by contract; the
  // smaller one is taken). Entries <= W are dropped.
  AckResult OnAck(uint64_t incarnation, uint64_t watermark, Clock::time_point now);

  // A reader of the mapper appeared or came back: everything unacknowledged goes again.
  void Rewind(RewindCause cause, Clock::time_point now);
  // Rewinds (cause kStall) and returns true if messages are in flight and the watermark has not
  // moved for stall_timeout.
  bool CheckStall(Clock::time_point now);

  uint64_t watermark() const { return watermark_; }
  uint64_t incarnation() const { return incarnation_; }
  uint64_t last_seq() const { return last_seq_; }
  // Highest seq written at least once.
  uint64_t max_sent_seq() const { return max_sent_seq_; }
  size_t size() const { return entries_.size(); }
  size_t in_flight() const { return cursor_; }
  size_t unsent() const { return entries_.size() - cursor_; }
  // Nothing held: every message added so far is acknowledged.
  bool empty() const { return entries_.empty(); }

  struct Counters {
    uint64_t first_sends = 0;
    uint64_t resends = 0;  // writes of a seq that had been written before
    uint64_t rewinds_reconnect = 0;
    uint64_t rewinds_incarnation = 0;
    uint64_t rewinds_stall = 0;
    uint64_t already_acknowledged = 0;  // Add()s at or below the watermark
  };
  const Counters& counters() const { return counters_; }
  const OutboxOptions& options() const { return options_; }

 private:
  void DropAcknowledged();

  OutboxOptions options_;
  // Messages with seq > watermark_, in seq order; [0, cursor_) sent since the last rewind.
  std::deque<OutboxMessage> entries_;
  size_t cursor_ = 0;
  uint64_t last_seq_ = 0;
  uint64_t max_sent_seq_ = 0;
  uint64_t watermark_ = 0;
  uint64_t incarnation_ = 0;
  // Last time the watermark moved, the outbox rewound, or sending started from idle.
  Clock::time_point last_progress_{};
  Counters counters_;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_OUTBOX_H_
