#include "slam/similarity/sparse_dot.h"

namespace tagfleet::slam {

double Dot(const SparseCounts& a, const SparseCounts& b) {
  double sum = 0.0;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->tag < j->tag) {
      ++i;
    } else if (j->tag < i->tag) {
      ++j;
    } else {
      sum += static_cast<double>(i->count) * static_cast<double>(j->count);
      ++i;
      ++j;
    }
  }
  return sum;
}

double SquaredNorm(const SparseCounts& a) {
  double sum = 0.0;
  for (const TagCount& c : a) sum += static_cast<double>(c.count) * static_cast<double>(c.count);
  return sum;
}

uint64_t Total(const SparseCounts& a) {
  uint64_t sum = 0;
  for (const TagCount& c : a) sum += c.count;
  return sum;
}

}  // namespace tagfleet::slam
