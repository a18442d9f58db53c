#ifndef TAGFLEET_SLAM_SIMILARITY_SINGLE_SIMILARITY_H_
#define TAGFLEET_SLAM_SIMILARITY_SINGLE_SIMILARITY_H_

#include <span>
#include <vector>

#include "slam/core/fingerprint.h"

namespace tagfleet::slam {

// cos(f_a, f'_a) of eq. 3 for one antenna; in [0, 1]. 0 if either side is empty.
double Cosine(const SparseCounts& a, const SparseCounts& b);

// S_single of eq. 4: the product over antennas of eq. 3, in [0, 1]. Symmetric.
// Returns 0 if the fingerprints have different numbers of antennas (they were not taken with the
// same antenna layout and are not comparable) or no antennas at all, and 0 whenever one antenna on
// either side detected nothing. Inputs must be canonical (see Canonicalize). Does not allocate.
double SingleSimilarity(const Fingerprint& a, const Fingerprint& b);

// Each antenna's SquaredNorm, for the overload below.
std::vector<double> AntennaSquaredNorms(const Fingerprint& f);

// SingleSimilarity with both sides' AntennaSquaredNorms given, for a caller that scores one
// fingerprint against many and keeps them: the merge then only sums the shared tags' products.
// Bit for bit the same value, as the sums of integer counts are exact in any order
// (sparse_dot.h).
double SingleSimilarity(const Fingerprint& a, std::span<const double> a_norms, const Fingerprint& b,
                        std::span<const double> b_norms);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_SINGLE_SIMILARITY_H_
