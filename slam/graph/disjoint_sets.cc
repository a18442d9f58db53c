#include "slam/graph/disjoint_sets.h"

#include <utility>

namespace tagfleet::slam {

size_t DisjointSets::Add() {
  parent_.push_back(parent_.size());
  size_.push_back(1);
  ++num_sets_;
  return parent_.size() - 1;
}

size_t DisjointSets::Find(size_t x) const {
  while (parent_[x] != x) x = parent_[x];
  return x;
}

size_t DisjointSets::Union(size_t a, size_t b) {
  a = Find(a);
  b = Find(b);
  if (a == b) return a;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
  --num_sets_;
  return a;
}

}  // namespace tagfleet::slam
