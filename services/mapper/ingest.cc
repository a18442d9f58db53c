#include "services/mapper/ingest.h"

#include <algorithm>

namespace tagfleet::mapper {

size_t ApproxBytes(const RobotMessage& message) {
  size_t bytes = sizeof(RobotMessage) + message.robot().capacity();
  if (message.is_inquiry()) {
    for (const slam::SparseCounts& counts :
         std::get<slam::Inquiry>(message.body).fingerprint.antennas)
      bytes += sizeof(counts) + counts.capacity() * sizeof(slam::TagCount);
  }
  return bytes;
}

void IngestSequencer::Erase(Robot& r, std::map<uint64_t, RobotMessage>::iterator it) {
  r.bytes -= ApproxBytes(it->second);
  auto h = std::lower_bound(r.was_held.begin(), r.was_held.end(), it->first);
  if (h != r.was_held.end() && *h == it->first) {
    r.was_held.erase(h);
    --total_held_;
  }
  r.waiting.erase(it);
}

void IngestSequencer::Seed(const std::string& robot, uint64_t last_applied) {
  Robot& r = robots_[robot];
  r.next = std::max(r.next, last_applied + 1);
  while (!r.waiting.empty() && r.waiting.begin()->first < r.next) Erase(r, r.waiting.begin());
}

OfferOutcome IngestSequencer::Offer(RobotMessage message) {
  ++counters_.offered;
  auto it = robots_.find(message.robot());
  if (it == robots_.end()) {
    if (robots_.size() >= options_.max_robots) {
      ++counters_.robot_limit;
      return OfferOutcome::kRobotLimit;
    }
    it = robots_.emplace(message.robot(), Robot{}).first;
  }
  Robot& r = it->second;
  const uint64_t seq = message.seq;
  if (seq < r.next || r.waiting.count(seq) != 0) {
    ++counters_.duplicates;
    return OfferOutcome::kDuplicate;
  }
  const size_t bytes = ApproxBytes(message);
  if (seq == r.next) {
    r.waiting.emplace(seq, std::move(message));
    r.bytes += bytes;
    return OfferOutcome::kReady;
  }
  // Ahead of a gap. Held messages are those with key > next. While the buffer is over a bound,
  // drop the newest: the arriving message or the highest one held, whichever is later, so that
  // what stays is what fills the gap soonest.
  for (;;) {
    const size_t held_now = r.waiting.size() - (r.waiting.count(r.next) != 0 ? 1 : 0);
    const bool full = held_now >= options_.max_held_per_robot;
    if (!full && r.bytes + bytes <= options_.max_held_bytes_per_robot) break;
    ++(full ? counters_.dropped_full : counters_.dropped_held_bytes);
    auto last = std::prev(r.waiting.end());
    if (last->first < seq || last->first == r.next) return OfferOutcome::kDroppedFull;
    Erase(r, last);
  }
  r.waiting.emplace(seq, std::move(message));
  r.bytes += bytes;
  r.was_held.insert(std::upper_bound(r.was_held.begin(), r.was_held.end(), seq), seq);
  ++total_held_;
  ++counters_.held;
  return OfferOutcome::kHeld;
}

const RobotMessage* IngestSequencer::Next(std::string_view robot) const {
  auto it = robots_.find(robot);
  if (it == robots_.end()) return nullptr;
  auto m = it->second.waiting.find(it->second.next);
  return m == it->second.waiting.end() ? nullptr : &m->second;
}

void IngestSequencer::Advance(std::string_view robot) {
  auto it = robots_.find(robot);
  if (it == robots_.end()) return;
  Robot& r = it->second;
  auto m = r.waiting.find(r.next);
  if (m == r.waiting.end()) return;
  if (!r.was_held.empty() && r.was_held.front() == r.next) ++counters_.reordered;
  Erase(r, m);
  ++r.next;
  ++counters_.applied;
}

uint64_t IngestSequencer::next_expected(std::string_view robot) const {
  auto it = robots_.find(robot);
  return it == robots_.end() ? 1 : it->second.next;
}

size_t IngestSequencer::held(std::string_view robot) const {
  auto it = robots_.find(robot);
  if (it == robots_.end()) return 0;
  return it->second.was_held.size();
}

size_t IngestSequencer::held_bytes(std::string_view robot) const {
  auto it = robots_.find(robot);
  return it == robots_.end() ? 0 : it->second.bytes;
}

size_t IngestSequencer::total_held() const { return total_held_; }

std::vector<std::string> IngestSequencer::robots() const {
  std::vector<std::string> out;
  for (const auto& [name, r] : robots_) out.push_back(name);
  return out;
}

}  // namespace tagfleet::mapper
