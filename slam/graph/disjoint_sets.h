#ifndef TAGFLEET_SLAM_GRAPH_DISJOINT_SETS_H_
#define TAGFLEET_SLAM_GRAPH_DISJOINT_SETS_H_

#include <cstddef>
#include <vector>

namespace tagfleet::slam {

// Union-find over 0..size()-1 with union by size, so Find is O(log n) even without path
// compression (which would need mutation in const accessors).
class DisjointSets {
 public:
  // Adds one singleton set and returns its element.
  size_t Add();
  size_t size() const { return parent_.size(); }
  size_t Find(size_t x) const;
  // Merges the sets of a and b; returns the new root. The larger set's root survives.
  size_t Union(size_t a, size_t b);
  bool Same(size_t a, size_t b) const { return Find(a) == Find(b); }
  size_t SetSize(size_t x) const { return size_[Find(x)]; }
  size_t NumSets() const { return num_sets_; }
  // Room for `n` elements, so that Add and copy-assignment up to that size do not reallocate.
  void Reserve(size_t n) {
    parent_.reserve(n);
    size_.reserve(n);
  }

 private:
  std::vector<size_t> parent_;
  std::vector<size_t> size_;
  size_t num_sets_ = 0;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_DISJOINT_SETS_H_
