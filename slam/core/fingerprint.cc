#include "slam/core/fingerprint.h"

#include <algorithm>

namespace tagfleet::slam {

void Canonicalize(SparseCounts& counts) {
  std::sort(counts.begin(), counts.end(),
            [](const TagCount& a, const TagCount& b) { return a.tag < b.tag; });
  size_t out = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (out > 0 && counts[out - 1].tag == counts[i].tag) {
      counts[out - 1].count += counts[i].count;
    } else {
      counts[out++] = counts[i];
    }
  }
  counts.resize(out);
  std::erase_if(counts, [](const TagCount& c) { return c.count == 0; });
}

bool IsCanonical(const SparseCounts& counts) {
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i].count == 0) return false;
    if (i > 0 && counts[i - 1].tag >= counts[i].tag) return false;
  }
  return true;
}

uint64_t Fingerprint::TotalCount() const {
  uint64_t total = 0;
  for (const auto& a : antennas)
    for (const auto& c : a) total += c.count;
  return total;
}

}  // namespace tagfleet::slam
