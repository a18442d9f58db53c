#ifndef TAGFLEET_FINGERPRINT_DB_SEQ_SET_H_
#define TAGFLEET_FINGERPRINT_DB_SEQ_SET_H_

#include <cstddef>
#include <cstdint>
#include <map>

namespace tagfleet::db {

// The set of message seqs (>= 1) seen from one robot, stored as a contiguous prefix 1..prefix()
// plus disjoint intervals above it. Messages arrive almost in order, so the intervals stay few and
// the set costs O(gaps) memory however many seqs it holds.
class SeqSet {
 public:
  bool Contains(uint64_t seq) const;
  // Adds seq; false if it was already present. seq must be >= 1.
  bool Insert(uint64_t seq);
  // Highest p such that every seq in 1..p is present (0 if seq 1 is missing).
  uint64_t prefix() const { return prefix_; }
  // Seqs present above prefix()+1 are held in this many intervals.
  size_t num_intervals() const { return above_.size(); }
  uint64_t size() const { return size_; }

 private:
  uint64_t prefix_ = 0;
  uint64_t size_ = 0;
  std::map<uint64_t, uint64_t> above_;  // start -> end (inclusive), start > prefix_ + 1.
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_SEQ_SET_H_
