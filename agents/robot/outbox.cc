#include "agents/robot/outbox.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace tagfleet::agent {

uint64_t Outbox::Add(OutboxMessage message) {
  assert(!full());
  const uint64_t seq = ++last_seq_;
  std::visit([seq](auto& msg) { msg.seq = seq; }, message);
  if (seq <= watermark_) {
    ++counters_.already_acknowledged;
    return seq;
  }
  entries_.push_back(std::move(message));
  return seq;
}

void Outbox::Restore(std::vector<OutboxMessage> held, uint64_t last_seq) {
  assert(entries_.empty() && last_seq_ == 0);
  for (OutboxMessage& m : held) {
    assert(SeqOf(m) <= last_seq);
    entries_.push_back(std::move(m));
  }
  last_seq_ = last_seq;
}

const OutboxMessage* Outbox::NextToSend() const {
  if (cursor_ >= entries_.size() || cursor_ >= options_.max_in_flight) return nullptr;
  return &entries_[cursor_];
}

void Outbox::MarkSent(Clock::time_point now) {
  assert(cursor_ < entries_.size());
  const uint64_t seq = SeqOf(entries_[cursor_]);
  if (seq <= max_sent_seq_) {
    ++counters_.resends;
  } else {
    ++counters_.first_sends;
    max_sent_seq_ = seq;
  }
  // The stall clock starts when something goes in flight, not when the last ack came.
  if (cursor_ == 0) last_progress_ = now;
  ++cursor_;
}

void Outbox::DropAcknowledged() {
  size_t dropped = 0;
  while (!entries_.empty() && SeqOf(entries_.front()) <= watermark_) {
    entries_.pop_front();
    ++dropped;
  }
  cursor_ -= std::min(cursor_, dropped);
}

Outbox::AckResult Outbox::OnAck(uint64_t incarnation, uint64_t watermark, Clock::time_point now) {
  if (incarnation == 0) return AckResult::kIgnored;
  if (incarnation == incarnation_) {
    if (watermark <= watermark_) return AckResult::kUnchanged;
    watermark_ = watermark;
    DropAcknowledged();
    last_progress_ = now;
    return AckResult::kAdvanced;
  }
  const bool first = incarnation_ == 0;
  incarnation_ = incarnation;
  // What was acknowledged stays acknowledged: those messages are gone from the outbox, so a
  // mapper that lost its store cannot get them back from here (the caller reports it).
  const bool backwards = watermark < watermark_;
  watermark_ = std::max(watermark_, watermark);
  DropAcknowledged();
  if (first) {
    last_progress_ = now;
    return AckResult::kAdvanced;
  }
  Rewind(RewindCause::kIncarnation, now);
  return backwards ? AckResult::kWatermarkBackwards : AckResult::kNewIncarnation;
}

void Outbox::Rewind(RewindCause cause, Clock::time_point now) {
  switch (cause) {
    case RewindCause::kReconnect:
      ++counters_.rewinds_reconnect;
      break;
    case RewindCause::kIncarnation:
      ++counters_.rewinds_incarnation;
      break;
    case RewindCause::kStall:
      ++counters_.rewinds_stall;
      break;
  }
  cursor_ = 0;
  last_progress_ = now;
}

bool Outbox::CheckStall(Clock::time_point now) {
  if (cursor_ == 0 || now - last_progress_ < options_.stall_timeout) return false;
  Rewind(RewindCause::kStall, now);
  return true;
}

}  // namespace tagfleet::agent
