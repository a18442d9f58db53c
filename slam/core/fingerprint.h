#ifndef TAGFLEET_SLAM_CORE_FINGERPRINT_H_
#define TAGFLEET_SLAM_CORE_FINGERPRINT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "slam/core/tag_dictionary.h"

namespace tagfleet::slam {

// How often one antenna (pair) detected one tag during an inquiry: f_{t,a}^{(k)} of the paper.
struct TagCount {
  TagIndex tag = 0;
  uint32_t count = 0;
  bool operator==(const TagCount&) const = default;
};

// A sparse tag -> count list, sorted by tag, without duplicates and without zero counts.
using SparseCounts = std::vector<TagCount>;

// Sorts by tag, sums duplicates and drops zeros, giving the canonical form above.
void Canonicalize(SparseCounts& counts);
bool IsCanonical(const SparseCounts& counts);

// f_t of the paper: one sparse count list per antenna. Antenna i is the i-th name of the
// dataset's (or robot's) antenna list; all fingerprints compared with each other share it.
struct Fingerprint {
  std::vector<SparseCounts> antennas;

  size_t num_antennas() const { return antennas.size(); }
  // Total detections over all antennas and tags.
  uint64_t TotalCount() const;
  bool operator==(const Fingerprint&) const = default;
};

// One reader inquiry of one robot.
struct Inquiry {
  std::string robot;
  double stamp_s = 0.0;
  Fingerprint fingerprint;
  bool operator==(const Inquiry&) const = default;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_FINGERPRINT_H_
