#include "services/mapper/ingest.h"

#include <algorithm>

namespace tagfleet::mapper {

void IngestSequencer::Seed(const std::string& robot, uint64_t last_applied) {
  Robot& r = robots_[robot];
  r.next = std::max(r.next, last_applied + 1);
  while (!r.waiting.empty() && r.waiting.begin()->first < r.next)
    r.waiting.erase(r.waiting.begin());
  while (!r.was_held.empty() && r.was_held.front() < r.next) {
    r.was_held.erase(r.was_held.begin());
    --total_held_;
  }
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
  if (seq == r.next) {
    r.waiting.emplace(seq, std::move(message));
    return OfferOutcome::kReady;
  }
  // Ahead of a gap. Held messages are those with key > next.
  const size_t held_now = r.waiting.size() - (r.waiting.count(r.next) != 0 ? 1 : 0);
  if (held_now >= options_.max_held_per_robot) {
    // Drop the newest: the arriving message or the highest one held, whichever is later, so that
    // what stays is what fills the gap soonest.
    auto last = std::prev(r.waiting.end());
    ++counters_.dropped_full;
    if (last->first < seq) return OfferOutcome::kDroppedFull;
    auto h = std::lower_bound(r.was_held.begin(), r.was_held.end(), last->first);
    if (h != r.was_held.end() && *h == last->first) r.was_held.erase(h);
    r.waiting.erase(last);
    --total_held_;
  }
  r.waiting.emplace(seq, std::move(message));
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
  r.waiting.erase(m);
  if (!r.was_held.empty() && r.was_held.front() == r.next) {
    r.was_held.erase(r.was_held.begin());
    ++counters_.reordered;
    --total_held_;
  }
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

size_t IngestSequencer::total_held() const { return total_held_; }

std::vector<std::string> IngestSequencer::robots() const {
  std::vector<std::string> out;
  for (const auto& [name, r] : robots_) out.push_back(name);
  return out;
}

}  // namespace tagfleet::mapper
