#ifndef TAGFLEET_SLAM_SIMILARITY_TEST_FINGERPRINTS_H_
#define TAGFLEET_SLAM_SIMILARITY_TEST_FINGERPRINTS_H_

// Fingerprint construction helpers shared by the similarity tests.

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "slam/core/fingerprint.h"

namespace tagfleet::slam::testing {

// Fp({{{1, 2}, {2, 1}}, {{3, 1}}}): antenna 0 saw tag 1 twice and tag 2 once, antenna 1 tag 3 once.
inline Fingerprint Fp(std::vector<SparseCounts> antennas) {
  Fingerprint f;
  f.antennas = std::move(antennas);
  return f;
}

// A canonical random fingerprint over tags [0, universe): each antenna is empty with probability
// p_empty, otherwise it holds 1..max_tags distinct tags with counts 1..max_count.
inline Fingerprint RandomFingerprint(std::mt19937& rng, size_t num_antennas, TagIndex universe = 24,
                                     double p_empty = 0.1, int max_tags = 8, int max_count = 6) {
  std::bernoulli_distribution empty(p_empty);
  std::uniform_int_distribution<int> num_tags(1, max_tags);
  std::uniform_int_distribution<uint32_t> count(1, static_cast<uint32_t>(max_count));
  std::vector<TagIndex> tags(universe);
  std::iota(tags.begin(), tags.end(), TagIndex{0});
  Fingerprint f;
  f.antennas.resize(num_antennas);
  for (SparseCounts& counts : f.antennas) {
    if (empty(rng)) continue;
    std::shuffle(tags.begin(), tags.end(), rng);
    const int k = std::min<int>(num_tags(rng), static_cast<int>(universe));
    for (size_t i = 0; i < static_cast<size_t>(k); ++i) counts.push_back({tags[i], count(rng)});
    Canonicalize(counts);
  }
  return f;
}

// Every count of antenna a multiplied by factors[a].
inline Fingerprint Scaled(const Fingerprint& f, const std::vector<uint32_t>& factors) {
  Fingerprint out = f;
  for (size_t a = 0; a < out.antennas.size(); ++a)
    for (TagCount& c : out.antennas[a]) c.count *= factors[a];
  return out;
}

inline bool AllAntennasNonEmpty(const Fingerprint& f) {
  return f.num_antennas() > 0 && std::all_of(f.antennas.begin(), f.antennas.end(),
                                             [](const SparseCounts& c) { return !c.empty(); });
}

}  // namespace tagfleet::slam::testing

#endif  // TAGFLEET_SLAM_SIMILARITY_TEST_FINGERPRINTS_H_
